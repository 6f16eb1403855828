"""The render stage's shards: decision points, heading rule, layout, determinism."""

from __future__ import annotations

import math

import numpy as np
import pyarrow.parquet as pq

from lvla.sim.frames import Shard, decision_steps, render_shard, trajectory_states
from lvla.sim.model import complete_mjcf, heading_sequence, next_heading
from lvla.sim.render import SceneRenderer
from lvla.sim.tables import frames_schema, images_of
from tests.sim.scenes import one_box


def test_decision_steps():
    assert decision_steps(25, 10).tolist() == [0, 10, 20]
    assert decision_steps(1, 10).tolist() == [0]


def test_heading_follows_travel_smoothed_and_holds_when_hovering():
    yaw = next_heading(np.array(0.0), np.array([0.0, 1.0, 0.0]), 0.5)
    assert yaw == math.pi / 4  # half way from east to north
    assert next_heading(np.array(1.0), np.array([0.0, 0.0, 0.5]), 0.5) == 1.0  # vertical motion: held
    path = np.array([[0, 0, 1], [1, 0, 1], [2, 0, 1], [2, 0, 1], [2, -1, 1.0]], dtype=float)
    yaws = heading_sequence(path, math.pi, 1.0)
    np.testing.assert_allclose(yaws, [math.pi, 0.0, 0.0, 0.0, -math.pi / 2])


def _shard(tmp_path, index=0):
    pos = np.column_stack([np.linspace(1.0, 2.0, 23), np.full(23, 4.0), np.full(23, 1.4)])
    vel = np.gradient(pos, 0.1, axis=0)
    return Shard(index, tmp_path / f"frames-{index:04d}.parquet", (7, 8), (0, 0), (pos, pos[:5]), (vel, vel[:5]),
                 {0: complete_mjcf(one_box())}, 16, 10, 0.5)  # fmt: skip


def test_shard_rows_states_and_pixels(tmp_path):
    shard = _shard(tmp_path)
    rows = render_shard(shard)
    table = pq.read_table(shard.path)
    assert table.schema.equals(frames_schema(16)) and rows == table.num_rows == 2 * (3 + 1)
    assert table.column("traj_id").to_pylist() == [7] * 6 + [8] * 2
    assert table.column("step").to_pylist() == [0, 0, 10, 10, 20, 20, 0, 0]
    assert table.column("camera").to_pylist() == ["ego", "room"] * 4
    states = np.array(table.column("state").to_pylist())
    full = trajectory_states(shard.positions[0], shard.velocities[0], np.array([5.0, 4.0, 0.0]), 0.5)
    np.testing.assert_allclose(states[[0, 2, 4], :], full[[0, 10, 20]])
    with SceneRenderer(shard.models[0], 16) as renderer:
        direct = renderer.render(full[[10], :4])
    np.testing.assert_array_equal(images_of(table, 16)[2], direct["ego"][0])


def test_rendering_twice_gives_identical_files(tmp_path):
    a, b = _shard(tmp_path / "a"), _shard(tmp_path / "b")
    render_shard(a)
    render_shard(b)
    assert a.path.read_bytes() == b.path.read_bytes()
