"""The normaliser: chunks as standardised offsets from the current position, and back."""

from dataclasses import replace

import numpy as np
import pytest
import torch

from lvla.models.checkpoint import load_policy, save_policy
from lvla.models.policy import Policy
from lvla.models.processor import Normalizer, Processor
from tests.models.test_policy import F1, F2, NORM, SMALL, _batch, _fixed

PER_K = Normalizer(((0.1, 0.0, 0.0), (0.2, 0.0, 0.0)), ((0.5, 0.5, 0.25), (1.0, 1.0, 0.5)), (0,) * 7, (1,) * 7)


def test_actions_are_standardised_offsets_per_chunk_index():
    origin = np.array([[2.0, 3.0, 1.0]])
    chunk = np.array([[[2.6, 3.5, 1.5], [3.2, 2.0, 0.0]]])
    # k = 0: ((0.6, 0.5, 0.5) - (0.1, 0, 0)) / (0.5, 0.5, 0.25); k = 1: ((1.2, -1, -1) - (0.2, 0, 0)) / (1, 1, 0.5)
    expected = torch.tensor([[[1.0, 1.0, 2.0], [1.0, -1.0, -2.0]]])
    torch.testing.assert_close(PER_K.actions(chunk, origin), expected)
    np.testing.assert_allclose(PER_K.metres(expected, origin), chunk, atol=1e-6)


def test_positions_is_differentiable():
    actions = torch.zeros(1, 2, 3, requires_grad=True)
    PER_K.positions(actions, np.zeros((1, 3))).sum().backward()
    torch.testing.assert_close(actions.grad, torch.tensor(PER_K.action_std, dtype=torch.float32).expand(1, 2, 3))


def test_fit_gives_per_index_statistics_with_a_floor():
    offsets = np.array([[[0.0, 0.0, 0.0], [1.0, 0.0, 2.0]], [[0.0, 0.0, 0.0], [3.0, 0.0, 4.0]]])
    norm = Normalizer.fit(offsets, np.arange(14.0).reshape(2, 7))
    np.testing.assert_array_equal(norm.action_mean, [[0.0, 0.0, 0.0], [2.0, 0.0, 3.0]])
    np.testing.assert_array_equal(norm.action_std, [[1e-3, 1e-3, 1e-3], [1.0, 1e-3, 1.0]])
    np.testing.assert_array_equal(norm.state_mean, np.arange(3.5, 10.5, 1.0))
    np.testing.assert_array_equal(norm.state_std, [3.5] * 7)
    assert not norm.action_mean.flags.writeable  # a normaliser never changes once fitted


@pytest.mark.parametrize("norm", [PER_K, Normalizer((0.0, 0.0, 0.0), (0.5, 0.5, 0.2), (0,) * 7, (1,) * 7)])
def test_round_trip_through_a_dict(norm):
    data = norm.to_dict()
    assert Normalizer.from_dict(data) == norm and all(isinstance(v, list) for v in data.values())
    assert norm != Normalizer.from_dict({**data, "state_std": [2.0] * 7})


def test_checkpoint_keeps_per_index_statistics(tmp_path):
    path = save_policy(tmp_path / "m.pt", Policy(SMALL), PER_K)
    assert load_policy(path, "train@x")[1] == PER_K


def test_a_checkpoint_of_other_code_is_refused_naming_the_stage(tmp_path):
    from lvla.artifacts import load_checkpoint, save_checkpoint
    from lvla.errors import CheckpointMismatch

    path = save_policy(tmp_path / "m.pt", Policy(SMALL), PER_K)
    state = load_checkpoint(path, "train@x")
    del state["config"]["scene_input"]  # written before the field existed
    save_checkpoint(state, path)
    with pytest.raises(CheckpointMismatch, match="written by other code.*dvc repro train@x"):
        load_policy(path, "train@x")


@pytest.mark.parametrize("spec", ["graph", "text"])
def test_the_prompt_laid_over_a_batch_scores_it_under_that_formula(spec):
    # what a formula-swap term relies on: one observation's batch under φ2 with φ1's prompt entries is its batch
    # under φ1, down to the loss, so the frames, states and scene need not be built twice
    cfg = replace(SMALL, spec_input=spec)
    torch.manual_seed(0)
    policy, processor = Policy(cfg), Processor(cfg, NORM)
    noise, time = _fixed(cfg)
    under_f1, under_f2 = _batch(cfg, F1), _batch(cfg, F2)
    swapped = under_f2 | processor.prompt(["fly to the top of the red shelf"] * 3, [F1] * 3)
    assert set(processor.prompt(["x"], [F1])) <= set(under_f1)
    (own,), (back,), (other,) = (
        policy.flow_losses(b, (b["actions"],), noise, time) for b in (under_f1, swapped, under_f2)
    )
    torch.testing.assert_close(back, own, rtol=0, atol=0)
    assert not torch.equal(other, own)
