"""The render stage's shards: decision points, heading rule, layout, determinism."""

from __future__ import annotations

import math

import numpy as np
import pyarrow.parquet as pq

from lvla.sim.episode import held
from lvla.sim.frames import RenderConfig, Shard, decision_steps, render_shard, trajectory_states
from lvla.sim.model import complete_mjcf, heading_sequence, next_heading
from lvla.sim.render import SceneRenderer
from lvla.sim.tables import frames_schema, images_of
from tests.sim.scenes import one_box


def test_decision_steps_cover_the_flight_then_the_hover():
    assert decision_steps(25, 10, 25, 30).tolist() == [0, 10, 20]  # the episode is the flight: no hover
    assert decision_steps(25, 10, 90, 30).tolist() == [0, 10, 20, 54, 84]  # 24 is the last flight sample
    assert decision_steps(1, 10, 1, 5).tolist() == [0]


def test_states_hold_the_final_sample_with_the_backward_difference_velocity():
    pos = np.array([[1.0, 4.0, 1.0], [1.2, 4.0, 1.0], [1.5, 4.0, 1.1]])
    full = trajectory_states(held(pos, 5), np.array([5.0, 4.0, 0.0]), 1.0, 10.0)
    np.testing.assert_allclose(full[:, :3], [pos[0], pos[1], pos[2], pos[2], pos[2]])
    np.testing.assert_allclose(full[:, 4:], [[0, 0, 0], [2.0, 0, 0], [3.0, 0, 1.0], [0, 0, 0], [0, 0, 0]], atol=1e-12)
    assert full[2, 3] == full[3, 3] == full[4, 3] == 0.0  # heading east, held at rest


def test_heading_follows_travel_smoothed_and_holds_when_hovering():
    yaw = next_heading(np.array(0.0), np.array([0.0, 1.0, 0.0]), 0.5)
    assert yaw == math.pi / 4  # half way from east to north
    assert next_heading(np.array(1.0), np.array([0.0, 0.0, 0.5]), 0.5) == 1.0  # vertical motion: held
    path = np.array([[0, 0, 1], [1, 0, 1], [2, 0, 1], [2, 0, 1], [2, -1, 1.0]], dtype=float)
    yaws = heading_sequence(path, math.pi, 1.0)
    np.testing.assert_allclose(yaws, [math.pi, 0.0, 0.0, 0.0, -math.pi / 2])


CFG = RenderConfig(
    resolution=16, stride=10, hover_stride=20, episode_steps=45, smoothing=0.5, rate_hz=10.0, shard_size=2
)


def _shard(tmp_path, index=0):
    pos = np.column_stack([np.linspace(1.0, 2.0, 23), np.full(23, 4.0), np.full(23, 1.4)])
    return Shard(
        index,
        tmp_path / f"frames-{index:04d}.parquet",
        (7, 8),
        (0, 0),
        (pos, pos[:5]),
        {0: complete_mjcf(one_box())},
        CFG,
    )


def test_shard_rows_states_and_pixels(tmp_path):
    shard = _shard(tmp_path)
    rows = render_shard(shard)
    table = pq.read_table(shard.path)
    assert table.schema.equals(frames_schema(16)) and rows == table.num_rows == 2 * (4 + 3)
    assert table.column("traj_id").to_pylist() == [7] * 8 + [8] * 6
    assert table.column("step").to_pylist()[::2] == [0, 10, 20, 42, 0, 24, 44]  # the flight, then the hover
    assert table.column("camera").to_pylist() == ["ego", "room"] * 7
    states = np.array(table.column("state").to_pylist())
    full = trajectory_states(held(shard.positions[0], 45), np.array([5.0, 4.0, 0.0]), 0.5, 10.0)
    np.testing.assert_allclose(states[[0, 2, 4, 6], :], full[[0, 10, 20, 42]])
    np.testing.assert_allclose(states[6, 4:], 0.0)  # at rest in the hover
    with SceneRenderer(shard.models[0], 16) as renderer:
        direct = renderer.render(full[[10], :4])
    np.testing.assert_array_equal(images_of(table, 16)[2], direct["ego"][0])


def test_rendering_twice_gives_identical_files(tmp_path):
    a, b = _shard(tmp_path / "a"), _shard(tmp_path / "b")
    render_shard(a)
    render_shard(b)
    assert a.path.read_bytes() == b.path.read_bytes()
