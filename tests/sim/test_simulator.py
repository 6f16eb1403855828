"""The batched closed-loop simulator."""

from __future__ import annotations

import numpy as np
import pytest

from lvla.crate.generate import instance_for
from lvla.crate.plan import plan_instance
from lvla.scenes.tasks import make_tasks
from lvla.scenes.warehouse import generate_warehouse
from lvla.sim.model import complete_mjcf
from lvla.sim.simulator import BatchSimulator
from tests.crate.instances import SMALL
from tests.defaults import scene_config, sim_config
from tests.sim.scenes import empty, line, one_box

EXACT = sim_config(sigma_w=0.0)


def test_flying_into_a_box_is_a_collision_at_the_right_step():
    sim = BatchSimulator(complete_mjcf(one_box()), EXACT)
    sim.reset(np.array([[2.05, 4.0, 1.4]]), seeds=[0])
    flags = sim.execute(line([2.05, 4.0, 1.4], [0.1, 0, 0], 10))[0]
    # the cylinder (radius 0.2) meets the box face x = 3.0 once the centre passes 2.8: after step 8 (2.85)
    assert flags.tolist() == [False] * 7 + [True] * 3
    assert sim.collisions[0] == flags.tolist()


def test_a_fast_step_does_not_jump_through_a_thin_box():
    thin = one_box(lo=(3.0, 3.0, 0.0), hi=(3.05, 5.0, 2.5))
    sim = BatchSimulator(complete_mjcf(thin), EXACT)
    sim.reset(np.array([[2.5, 4.0, 1.4]]), seeds=[0])
    assert sim.execute(np.array([[[3.0, 4.0, 1.4]]]))[0, 0]  # 0.5 m in one step, through a 5 cm wall


def test_velocity_limit_per_axis():
    sim = BatchSimulator(complete_mjcf(empty()), sim_config(sigma_w=0.0, v_max=2.0))
    sim.reset(np.array([[1.0, 1.0, 1.0]]), seeds=[0])
    sim.execute(np.array([[[9.0, 1.05, 1.0]] * 3]))
    steps = np.diff(sim.trajectory()[0], axis=0)
    np.testing.assert_allclose(steps[:, 0], 0.2)  # v_max / rate_hz
    np.testing.assert_allclose(steps[0, 1], 0.05)


def test_disturbance_is_seeded_and_batched_equals_one_by_one():
    xml, settings = complete_mjcf(empty()), sim_config(sigma_w=0.05)
    starts = np.array([[2.0, 2.0, 1.0], [5.0, 4.0, 1.5], [7.0, 6.0, 2.0]])
    chunks = np.repeat(starts[:, None, :], 5, axis=1) + [0.1, 0.0, 0.0]
    batch = BatchSimulator(xml, settings)
    batch.reset(starts, seeds=[11, 12, 13])
    batch.execute(chunks)
    for i, seed in enumerate([11, 12, 13]):
        single = BatchSimulator(xml, settings)
        single.reset(starts[i : i + 1], seeds=[seed])
        single.execute(chunks[i : i + 1])
        np.testing.assert_array_equal(single.trajectory()[0], batch.trajectory()[i])
    other = BatchSimulator(xml, settings)
    other.reset(starts, seeds=[21, 22, 23])
    other.execute(chunks)
    assert not np.array_equal(other.trajectory(), batch.trajectory())
    noise = batch.trajectory()[:, 1:] - chunks
    assert 0.01 < noise.std() < 0.1  # σ_w = 0.05 per axis


def test_dynamic_mode_tracks_and_collides():
    sim = BatchSimulator(complete_mjcf(one_box()), sim_config(mode="dynamic", sigma_w=0.0))
    sim.reset(np.array([[1.0, 1.0, 1.0], [2.05, 4.0, 1.4]]), seeds=[0, 1])
    hover = np.repeat(np.array([[[1.5, 1.2, 1.3]], [[3.5, 4.0, 1.4]]]), 30, axis=1)
    flags = sim.execute(hover)
    np.testing.assert_allclose(sim.trajectory()[0, -1], [1.5, 1.2, 1.3], atol=0.02)  # settles on its setpoint
    assert not flags[0].any() and flags[1].any()  # the second one is driven into the box
    speeds = np.abs(np.diff(sim.trajectory()[0], axis=0)) * 10
    assert speeds.max() <= 5.0 + 1e-9


def test_observe_returns_frames_and_states():
    sim = BatchSimulator(complete_mjcf(one_box()), EXACT, resolution=16)
    sim.reset(np.array([[1.0, 4.0, 1.4], [1.0, 2.0, 1.0]]), seeds=[0, 1])
    obs = sim.observe()
    assert obs["ego"].shape == obs["room"].shape == (2, 16, 16, 3) and obs["state"].shape == (2, 4)
    with pytest.raises(ValueError, match=r"action chunks must have shape \(2, K, 3\)"):
        sim.execute(np.zeros((3, 4, 3)))


def test_replaying_certified_demonstrations_never_collides():
    """CRATE certifies δ-clearance and the drone fits in δ: flown exactly, no contact at all."""
    warehouse = generate_warehouse(0, scene_config(), np.random.default_rng(4))
    sim = BatchSimulator(complete_mjcf(warehouse), EXACT)
    for task in make_tasks(warehouse, np.random.default_rng(5)):
        trajectories, _ = plan_instance(instance_for(warehouse, task), SMALL, seed=task.task_id)
        if not trajectories:
            continue
        length = max(len(t.position) for t in trajectories)
        chunks = np.stack(
            [
                np.concatenate([t.position[1:], np.repeat(t.position[-1:], length - len(t.position), 0)])
                for t in trajectories
            ]
        )
        sim.reset(np.stack([t.position[0] for t in trajectories]), seeds=list(range(len(trajectories))))
        assert not sim.execute(chunks).any()
        for traj, flown in zip(trajectories, sim.trajectory(), strict=True):
            np.testing.assert_allclose(flown[: len(traj.position)], traj.position, atol=1e-9)


def test_heading_and_velocity_follow_the_commands_not_the_disturbance():
    sim = BatchSimulator(complete_mjcf(empty()), sim_config(sigma_w=0.05))
    sim.reset(np.array([[1.0, 4.0, 1.0]]), seeds=[3])
    yaw0 = sim.states[0, 3]
    np.testing.assert_array_equal(sim.velocities, [[0.0, 0.0, 0.0]])  # nothing commanded yet
    sim.execute(np.repeat([[[1.0, 4.0, 1.0]]], 20, axis=1))  # hold the start: hover under 5 cm gusts
    assert sim.states[0, 3] == yaw0 and not np.allclose(sim.states[0, :3], [1.0, 4.0, 1.0])
    np.testing.assert_array_equal(sim.velocities, [[0.0, 0.0, 0.0]])
    sim.execute(line([1.0, 4.0, 1.0], [0.0, 0.2, 0.0], 3))  # fly north at 2 m/s
    np.testing.assert_allclose(sim.velocities, [[0.0, 2.0, 0.0]], atol=1e-12)
    assert sim.states[0, 3] != yaw0
