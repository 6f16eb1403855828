"""The demonstrations' lookups that the objectives draw from (lvla.train.data)."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from lvla.models.processor import Processor
from lvla.train.objectives import pair_batch
from tests.defaults import objective_config
from tests.train.toy import NORM, config, demonstrations

DEVICE = torch.device("cpu")


@pytest.mark.parametrize(("max_gap", "steps"), [(None, [0, 10, 20]), (1.0, [0, 10]), (0.5, [0])])
def test_comparable_steps_keep_the_steps_where_the_violating_rollout_is_near(max_gap, steps):
    # toy rollouts 1 and 0 start together; at step s they are s / 29 · ‖(2.0, 0, 0.2)‖ apart: 0, 0.693, 1.386 m
    assert demonstrations().comparable_steps(1, 0, max_gap) == steps


@pytest.mark.parametrize(("max_gap", "horizon", "steps"), [(None, 10, [0, 10]), (None, 9, [0]), (0.5, 20, [0])])
def test_comparable_steps_stop_at_the_window_horizon(max_gap, horizon, steps):
    # flight steps 0, 10, 20 as above; the horizon keeps those <= it before the gap rule applies
    assert demonstrations().comparable_steps(1, 0, max_gap, horizon) == steps


def test_comparable_steps_fall_back_to_the_closest_step():
    demos = demonstrations()
    demos.positions[0] = demos.positions[1] + np.array([0.0, 0.0, 3.0])  # 3 m above rollout 1 ...
    demos.positions[0][10, 2] -= 1.0  # ... but 2 m at step 10
    assert demos.comparable_steps(1, 0, 0.5) == [10]


def test_pair_windows_lie_where_the_rollouts_are_comparable():
    demos, cfg = demonstrations(), config()
    s = objective_config(windows=2, pairs_per_step=1, window_gap=0.5)
    generator = torch.Generator().manual_seed(0)
    batch, *_ = pair_batch(Processor(cfg, NORM), demos, np.array([[1, 0, 0]]), s, generator, DEVICE)
    # both windows are step 0 (the only step within 0.5 m), drawn with replacement: rollout 1's frame at 0 twice
    frame = demos.ego[demos.frame_index[(1, 0)]]
    np.testing.assert_array_equal(batch["ego"].numpy()[:, 0, 0], np.stack([frame, frame])[:, 0, 0])


def test_shared_starts_give_each_chunk_the_nearest_other_starts_of_its_group():
    from lvla.train.data import nearest_in_group, shared_start_samples

    demos = demonstrations()
    demos.positions[2] = demos.positions[2] + np.array([0.3, 0.0, 0.0])  # 0.3 m from the others' common start
    rows = [(0, 0, 7), (1, 1, 7), (2, 0, 7), (3, 1, 8)]  # (traj, formula, group); rollout 3 is alone in group 8
    # row 0: rollout 1 at 0 m beats 2 at 0.3 m; row 1: 0 beats 2; row 2: 0 and 1 both 0.3 m, the first kept
    expected = [[1, 0, 0, 0], [0, 0, 1, 1], [0, 0, 0, 2]]
    np.testing.assert_array_equal(shared_start_samples(rows, nearest_in_group(rows, demos, 1)), expected)
    assert shared_start_samples(rows, nearest_in_group(rows, demos, 2)).tolist()[:2] == [[1, 0, 0, 0], [2, 0, 0, 0]]


def test_a_shared_start_is_labelled_with_the_other_rollouts_chunk_from_its_own_start():
    from lvla.train.objectives import _batch

    demos, cfg = demonstrations(), config(scene_input="assets", spec_input="none")
    demos.positions[1] = demos.positions[1] + np.array([0.2, -0.1, 0.0])  # rollout 1 starts elsewhere
    processor = Processor(cfg, NORM)
    shared = _batch(processor, demos, np.array([1]), np.array([0]), None, DEVICE, labels=np.array([0]))
    own_0 = _batch(processor, demos, np.array([0]), np.array([0]), None, DEVICE)
    own_1 = _batch(processor, demos, np.array([1]), np.array([0]), None, DEVICE)
    torch.testing.assert_close(shared["actions"], own_0["actions"])  # rollout 0's offsets from its own start ...
    assert torch.equal(shared["ego"], own_1["ego"]) and torch.equal(shared["state"], own_1["state"])  # ... seen from 1
    assert not torch.equal(shared["actions"], own_1["actions"])


def test_merged_chunks_close_the_offset_linearly_then_run_on_the_label_path():
    from lvla.train.objectives import merged_chunks

    chunks = np.zeros((1, 4, 3))  # the label rollout hovers at its start (the origin) for four actions
    offset = np.array([[0.4, -0.2, 0.0]])  # the context starts 0.4 m east, 0.2 m south of it
    out = merged_chunks(chunks, offset, 2)
    # taken from the context's start (+offset): action 1 keeps half the offset, action 2 on reaches the label path
    np.testing.assert_allclose(out[0] + offset[0], [[0.2, -0.1, 0.0], [0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0, 0, 0]])


def test_a_merged_shared_start_flies_onto_the_other_rollouts_path():
    from lvla.train.objectives import _batch

    demos, cfg = demonstrations(), config(scene_input="assets", spec_input="none")
    demos.positions[1] = demos.positions[1] + np.array([0.2, -0.1, 0.0])  # rollout 1 starts elsewhere
    processor = Processor(cfg, NORM)
    shared = _batch(processor, demos, np.array([1]), np.array([0]), None, DEVICE, labels=np.array([0]), merge=1)
    metres = processor.normalizer.positions(shared["actions"], demos.position_at(1, 0)[None])  # from 1's start
    np.testing.assert_allclose(metres[0].numpy(), demos.chunk_at(0, 0), atol=1e-5)  # exactly rollout 0's positions
    unmerged = _batch(processor, demos, np.array([1]), np.array([0]), None, DEVICE, labels=np.array([0]))
    own = _batch(processor, demos, np.array([1]), np.array([0]), None, DEVICE, merge=1)  # own samples: no change
    assert not torch.allclose(shared["actions"], unmerged["actions"])
    torch.testing.assert_close(
        own["actions"], _batch(processor, demos, np.array([1]), np.array([0]), None, DEVICE)["actions"]
    )


def test_a_shared_start_weight_repeats_only_the_shared_start_samples(tmp_path):
    import pyarrow as pa

    from lvla.artifacts import write_parquet
    from lvla.curate.tables import DEMOS_SCHEMA
    from lvla.train.data import read_d_plus

    demos = demonstrations()
    rows = {"traj_id": [0, 1], "formula_id": [0, 1], "group_id": [7, 7], "window_starts": [[0, 10], [0]]}
    path = write_parquet(pa.table(rows), tmp_path / "demos.parquet", DEMOS_SCHEMA)
    own = [[0, 0, 0, 0], [0, 10, 0, 0], [1, 0, 1, 1]]  # (context, step, φ, label): the label is the context's own
    shared = [[1, 0, 0, 0], [0, 0, 1, 1]]  # each row's chunk at the other's start
    assert read_d_plus(path, demos, shared_starts=1).tolist() == own + shared
    assert read_d_plus(path, demos, shared_starts=1, shared_weight=3).tolist() == own + shared * 3
    assert read_d_plus(path, demos).tolist() == [r[:3] for r in own]  # off: the paper's D⁺


def test_shared_windows_label_later_steps_only_where_the_two_rollouts_still_fly_together():
    from lvla.train.data import nearest_in_group, shared_window_samples

    demos = demonstrations()
    steps = [s for s in demos.flight_steps_of(0) if s > 0 and (1, s) in demos.frame_index]
    apart = {s: float(np.linalg.norm(demos.position_at(0, s) - demos.position_at(1, s))) for s in steps}
    gap = 1.0  # rollouts 0 and 1 part: 0.69 m apart at τ = 10, 1.39 m at τ = 20
    rows = [(0, 0, 7, [0, *steps]), (1, 1, 7, [0, *steps])]
    out = shared_window_samples(rows, demos, gap, nearest_in_group([r[:3] for r in rows], demos, 1))
    expected = [[1, s, 0, 0] for s in steps if apart[s] <= gap] + [[0, s, 1, 1] for s in steps if apart[s] <= gap]
    assert expected == [[1, 10, 0, 0], [0, 10, 1, 1]]  # never τ = 0: that is the shared starts' own
    assert out.tolist() == expected


def test_unsatisfied_in_group_are_the_groups_formulas_a_rollout_has_no_d_plus_row_under(tmp_path):
    import pyarrow as pa

    from lvla.artifacts import write_parquet
    from lvla.curate.tables import DEMOS_SCHEMA
    from lvla.train.data import unsatisfied_in_group

    # group 7 holds φ0 (rollout 0), φ1 (rollouts 0, 1), φ2 (rollout 1); group 8 holds φ3 (rollout 2) alone
    rows = {"traj_id": [0, 0, 1, 1, 2], "formula_id": [0, 1, 1, 2, 3], "group_id": [7, 7, 7, 7, 8]}
    rows["window_starts"] = [[0]] * 5
    path = write_parquet(pa.table(rows), tmp_path / "demos.parquet", DEMOS_SCHEMA)
    out = unsatisfied_in_group(path)
    assert {t: f.tolist() for t, f in out.items()} == {0: [2], 1: [0]}  # rollout 2 fails no formula of its group


def test_formula_swaps_are_the_violated_formulas_in_stage_2_and_the_groups_unsatisfied_ones_in_flow_matching(tmp_path):
    import pyarrow as pa

    from lvla.artifacts import write_parquet
    from lvla.curate.tables import DEMOS_SCHEMA
    from lvla.train.data import formula_swaps

    rows = {"traj_id": [0, 0, 1], "formula_id": [0, 1, 1], "group_id": [7, 7, 7], "window_starts": [[0]] * 3}
    path = write_parquet(pa.table(rows), tmp_path / "demos.parquet", DEMOS_SCHEMA)
    pairs = np.array([[1, 0, 0], [0, 1, 1], [3, 2, 0], [3, 1, 1]])  # (p⁺, p⁻, φ): 0 fails φ0, 1 φ1, 2 φ0
    as_lists = lambda out: {t: f.tolist() for t, f in out.items()}  # noqa: E731
    assert as_lists(formula_swaps("ipo", pairs, path)) == {0: [0], 1: [1], 2: [0]}  # from P alone
    assert as_lists(formula_swaps("flow_matching", np.zeros((0, 3)), path)) == {1: [0]}  # from D⁺'s groups
