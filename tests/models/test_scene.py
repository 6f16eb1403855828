"""The scene tokens: one per asset and one for the start pad, words shared with the instructions."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from lvla.models.processor import state_features
from lvla.models.scene import SceneTokens, scene_batch
from lvla.models.tokenizer import Tokenizer
from tests.sim.scenes import empty, one_box


def test_an_asset_token_is_its_words_and_its_box_in_the_room_and_from_the_drone():
    tokenizer = Tokenizer()
    tokens = SceneTokens.of(one_box(), tokenizer)
    ids = tokenizer.index
    np.testing.assert_array_equal(tokens.words, [[ids["red"], ids["crate"]], [ids["start"], ids["pad"]]])
    # the red crate spans (3, 3, 0)-(4, 5, 2.5) of a 10 x 8 x 3.2 room; S is (0.8, 3.8, 1.3)-(1.2, 4.2, 1.5)
    features = tokens.features(np.array([1.0, 4.0, 1.4]))
    np.testing.assert_allclose(features[0, :6], [0.3, 0.375, 0.0, 0.4, 0.625, 2.5 / 3.2], rtol=1e-6)
    np.testing.assert_allclose(features[1, :6], [0.08, 0.475, 1.3 / 3.2, 0.12, 0.525, 1.5 / 3.2], rtol=1e-6)
    np.testing.assert_allclose(features[0, 6:], np.array([2.0, -1.0, -1.4, 3.0, 1.0, 1.1]) / 5.0, rtol=1e-6)
    assert tokenizer.tokens("fly to the front of the red crate")[-2:] == ["red", "crate"]  # the same ids


def test_mentions_rank_the_assets_in_the_order_the_instruction_names_them():
    tokens = SceneTokens.of(one_box(), Tokenizer())
    np.testing.assert_array_equal(
        tokens.mentions("fly to the front of the red crate, then return to the start pad"), [1, 2]
    )
    np.testing.assert_array_equal(tokens.mentions("fly to the start pad"), [0, 1])


def test_a_batch_pads_to_the_largest_scene_and_masks_the_padding():
    tokenizer = Tokenizer()
    scenes = [SceneTokens.of(one_box(), tokenizer), SceneTokens.of(empty(), tokenizer)]
    batch = scene_batch(scenes, np.zeros((2, 3)), ["fly to the red crate", "fly to the start pad"])
    assert batch["scene_words"].shape == (2, 2, 2) and batch["scene_boxes"].shape == (2, 2, 12)
    assert batch["scene_mentions"].tolist() == [[1, 0], [1, 0]]
    assert batch["scene_mask"].tolist() == [[True, True], [True, False]]
    assert torch.equal(batch["scene_words"][1, 1], torch.zeros(2, dtype=torch.long))


def test_state_features_encode_the_heading_without_a_jump_and_the_time():
    states = np.array([[1.0, 2.0, 3.0, np.pi - 1e-6, 0.1, 0.2, 0.3], [1.0, 2.0, 3.0, -np.pi + 1e-6, 0.0, 0.0, 0.0]])
    features = state_features(states, np.array([0, 40]), use_time=True)
    assert features.shape == (2, 9)
    np.testing.assert_allclose(features[0, 3:5], features[1, 3:5], atol=1e-5)  # ±π: the same sine and cosine
    np.testing.assert_allclose(features[:, 8], [0, 40])
    assert state_features(states, np.array([0, 40]), use_time=False).shape == (2, 8)


@pytest.mark.parametrize("scene", ["referenced", "assets", "none"])
def test_the_scene_tokens_join_the_prefix(scene):
    from dataclasses import replace

    from lvla.models.policy import Policy
    from tests.models.test_policy import SMALL, _batch

    cfg = replace(SMALL, scene_input=scene)
    policy, batch = Policy(cfg), _batch(cfg)
    tokens, mask = policy.prefix(batch, policy.spec_tokens(batch))
    extra = 0 if scene == "none" else 2  # one_box: the red crate and the start pad
    without, _ = Policy(replace(SMALL, scene_input="none")).prefix(batch, policy.spec_tokens(batch))
    assert tokens.shape[1] == without.shape[1] + extra and mask.shape == tokens.shape[:2]
