"""Open loop on demonstration frames: chunk errors, path errors, next-target entries, frame picking."""

from __future__ import annotations

import numpy as np
import torch

from lvla.diagnose.geometry import (
    box_depth,
    box_distance,
    nearest_path_distance,
    path_distance,
    visit_depths,
)
from lvla.diagnose.openloop import chunk_indices, openloop, phase_of, pick_frames
from lvla.diagnose.sampling import frame_batch, key_noise, sample_chunks
from lvla.evaluate.metrics import ordered_visits, visit_steps
from lvla.models.policy import Policy
from lvla.models.processor import Processor
from tests.diagnose.helpers import CFG, Replay, frame_set
from tests.train.toy import NORM


def _own_chunks(demos, keys) -> torch.Tensor:
    true = np.stack([demos.chunk_at(int(t), int(s)) for t, s in keys])
    _, _, states = demos.observations(keys[:, 0], keys[:, 1])
    return NORM.actions(true, states[:, :3])


def test_a_policy_returning_the_demonstrations_own_chunk_has_zero_error():
    demos, meta = frame_set()
    keys = np.array(sorted(demos.frame_index), dtype=np.int64)
    out = openloop(Replay(_own_chunks(demos, keys)), Processor(CFG, NORM), demos, meta, keys, None, seed=0)
    assert out["k"] == [0, 5] and out["frames"] == 24
    for phase, frames in (("tau0", 6), ("flight", 12), ("hover", 6)):
        b = out[phase]
        assert b["frames"] == frames
        for name in ("err", "path_err_own", "path_err_task"):
            assert b[f"{name}_k5_m"]["max"] < 1e-5, (phase, name)
        assert b["resample_spread_k5_m"]["max"] == 0.0  # the stub ignores the noise
    # flight frames at step 20: the chunk ends at the demo's end, inside its target box
    assert out["flight"]["windows_demo_enters_next_target"] == 6 and out["flight"]["pred_enters_next_target"] == 100.0
    assert out["flight"]["pred_min_dist_to_next_target_m"]["max"] == 0.0
    assert out["hover"]["hold_still_err_k5_m"]["max"] < 1e-12  # the hover chunk is the rest state held
    assert out["tau0"]["hold_still_err_k5_m"]["mean"] > 0.2


def test_a_real_policy_gives_finite_errors_and_its_noise_matters():
    torch.manual_seed(0)
    demos, meta = frame_set()
    keys = np.array(sorted(demos.frame_index), dtype=np.int64)
    out = openloop(Policy(CFG).eval(), Processor(CFG, NORM), demos, meta, keys, None, seed=0)
    assert out["tau0"]["err_k5_m"]["mean"] > 0 and np.isfinite(out["hover"]["err_k0_m"]["mean"])
    assert out["tau0"]["resample_spread_k5_m"]["mean"] > 0


def test_noise_is_per_frame_and_the_batch_is_the_training_batch():
    demos, _ = frame_set()
    keys = np.array([[0, 0], [1, 10], [2, 35]])
    a, b = key_noise(0, keys, 6), key_noise(0, keys[1:], 6)
    assert torch.equal(a[1:], b) and not torch.equal(key_noise(0, keys, 6, draw=1), a)
    processor = Processor(CFG, NORM)
    batch, states = frame_batch(processor, demos, keys, None)
    same, _ = frame_batch(processor, demos, keys, None, instructions=[demos.instructions[int(t)] for t in keys[:, 0]])
    assert all(torch.equal(batch[k], same[k]) for k in batch)
    np.testing.assert_array_equal(
        states[:, :3], [demos.positions[0][0], demos.positions[1][10], demos.positions[2][29]]
    )
    torch.manual_seed(0)
    policy = Policy(CFG).eval()
    whole = sample_chunks(policy, processor, demos, keys, None, 0)
    alone = sample_chunks(policy, processor, demos, keys[2:], None, 0)
    np.testing.assert_allclose(whole[2:], alone, atol=1e-5)  # a frame's chunk does not depend on its batch


def test_frames_are_picked_a_third_per_phase_and_deterministically():
    lengths = {0: 30, 1: 30}
    keys = np.array([[t, s] for t in (0, 1) for s in [0, *range(5, 29, 5), 29, 35, 45, 55]])
    picked = pick_frames(keys, lengths, 6, seed=3)
    phases = [phase_of(int(s), 30) for _, s in picked]
    assert sorted(phases) == ["flight"] * 2 + ["hover"] * 2 + ["tau0"] * 2
    np.testing.assert_array_equal(picked, pick_frames(keys, lengths, 6, seed=3))
    assert len(pick_frames(keys, lengths, 9, seed=3)) == 9
    assert len(pick_frames(keys, lengths, None, seed=3)) == len(keys)
    assert chunk_indices(40) == (0, 9, 39) and chunk_indices(6) == (0, 5)


def test_geometry():
    boxes = np.array([[[0, 0, 0], [1, 1, 1]], [[2, 0, 0], [3, 1, 1]]], dtype=float)
    path = np.array([[-1, 0.5, 0.5], [0.5, 0.5, 0.5], [1.5, 0.5, 0.5], [2.5, 0.5, 0.5], [0.9, 0.5, 0.5]])
    assert visit_steps(path, boxes) == [1, 3] and ordered_visits(path, boxes)
    assert visit_steps(path, boxes[::-1]) == [3, 4] and visit_steps(path[:3], boxes) == [1]
    assert visit_depths(path, boxes) == [0.5, 0.5]
    assert (
        box_distance(np.array([1.5, 0.5, 0.5]), boxes[0]) == 0.5
        and box_depth(np.array([0.5, 0.5, 0.5]), boxes[0]) == 0.5
    )
    line = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]])
    np.testing.assert_allclose(path_distance(np.array([[0.5, 0.3, 0], [3, 0, 0]]), line), [0.3, 1.0])
    np.testing.assert_allclose(nearest_path_distance(np.array([[0.5, 0.3, 0]]), [line, line + [0, 0.2, 0]]), [0.1])
