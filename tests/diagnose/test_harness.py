"""Harness sanity: demonstrations' own commands through the eval's simulator, scored as the eval scores."""

from __future__ import annotations

import numpy as np

from lvla.diagnose.harness import harness, replay, summarize
from lvla.diagnose.inputs import Demo
from lvla.diagnose.settings import DiagnoseConfig
from lvla.diagnose.tracing import TracingSimulator, geom_kind
from lvla.sim.model import complete_mjcf
from lvla.sim.simulator import BatchSimulator
from tests.defaults import sim_config
from tests.diagnose.helpers import GOAL, inputs, settings, straight
from tests.sim.scenes import line, one_box

THROUGH = Demo(0, 0, 0, "reach", straight((1.0, 4.0, 1.4), (2.4, 4.0, 1.25), 30), GOAL[None])
INTO_CRATE = Demo(1, 0, 0, "reach", straight((1.0, 4.2, 1.4), (3.2, 4.2, 1.4), 30), GOAL[None])


def test_a_straight_demonstration_through_the_target_is_a_visit_without_collision():
    (r,) = replay(complete_mjcf(one_box()), [THROUGH], settings(steps=50, apq=10), [7])
    assert r["nl_task"] and r["demo_nl_task"] and not r["collision"]
    assert r["max_tracking_error"] < 1e-9  # σ_w = 0 and every step within v_max: the commands are flown exactly
    assert r["visit_depths"][0] > 0.1


def test_a_demonstration_into_the_crate_collides_with_an_obstacle():
    records = replay(complete_mjcf(one_box()), [THROUGH, INTO_CRATE], settings(steps=50, apq=10), [7, 8])
    assert not records[0]["collision"]
    assert records[1]["collision"] and records[1]["hit"] == ["obstacle"] and records[1]["first_collision"] > 0
    s = summarize(records)
    assert (s["nl_task"], s["collision"], s["collided_with"]) == (100.0, 50.0, {"obstacle": 1})
    assert s["failed_by_family"] == {"reach": 1}


def test_harness_at_the_params_disturbance_and_at_zero(monkeypatch):
    cfg = DiagnoseConfig(settings(steps=50, apq=10, sigma_w=0.01), 0, ("x", "y", "z"))
    out = harness(inputs({0: THROUGH}), cfg)
    assert list(out) == ["sigma_w=0.01", "sigma_w=0"]
    assert out["sigma_w=0"]["max_tracking_error_m"]["max"] == 0.0
    assert 0 < out["sigma_w=0.01"]["max_tracking_error_m"]["max"] < 0.1
    assert all(v["nl_task"] == 100.0 and v["collision"] == 0.0 for v in out.values())


def test_tracing_simulator_is_the_batch_simulator_and_names_what_was_hit():
    xml, sim_cfg = complete_mjcf(one_box()), sim_config(sigma_w=0.01)
    starts = np.array([[2.05, 4.0, 1.4], [1.0, 2.0, 1.0]])
    chunk = np.concatenate([line([2.05, 4.0, 1.4], [0.1, 0, 0], 10), line([1.0, 2.0, 1.0], [0, 0, -0.2], 10)])
    ref, sim = BatchSimulator(xml, sim_cfg), TracingSimulator(xml, sim_cfg)
    for s in (ref, sim):
        s.reset(starts, seeds=[3, 4])
        s.execute(chunk)
    np.testing.assert_array_equal(ref.trajectory(), sim.trajectory())
    assert (
        ref.collisions == sim.collisions
        and ref.yaws == sim.yaws
        and ref.commands[0][-1].tolist() == chunk[0, -1].tolist()
    )
    assert sim.touched[0][-1] == ("obstacle",) and ("floor",) in sim.touched[1]
    assert [bool(t) for t in sim.touched[0]] == sim.collisions[0]
    assert [geom_kind(n) for n in ("floor", "wall_ceiling", "wall_east", "obstacle_3", "drone")] == [
        "floor",
        "ceiling",
        "wall",
        "obstacle",
        "other",
    ]
