"""CRATE end to end on instances: every emitted trajectory is admissible, checked independently at 1 kHz."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lvla.crate.admissible import check
from lvla.crate.corridor import build_corridor
from lvla.crate.geometry import inflate, segments_hit_boxes
from lvla.crate.plan import inner_box, plan_instance
from lvla.crate.roadmap import alternative_routes, build_roadmap
from lvla.crate.tables import trajectories_from_table, trajectories_table
from tests.crate.checker import problems, samples_match
from tests.crate.instances import SMALL, random_instance, two_walls, walled_in_target


def _independently_admissible(trajectories, instance, spec):
    for traj in trajectories:
        assert problems(traj, instance, spec.clearance, spec.qp.v_max, spec.qp.a_max, spec.t_max) == []
        assert samples_match(traj)
        check(traj, instance, spec)  # the generator's own check agrees


def test_two_walls_instance():
    instance = two_walls()
    trajectories, counts = plan_instance(instance, SMALL, seed=3)
    assert counts["trajectories_kept"] == len(trajectories) == SMALL.max_trajectories
    assert counts["routes_found"] == 2 and counts["corridors_discarded"] == 0
    _independently_admissible(trajectories, instance, SMALL)
    assert len({t.route for t in trajectories}) == 2  # kept set spreads over the routes
    assert all(SMALL.duration_range[0] - 0.1 <= t.duration <= SMALL.duration_range[1] + 0.1 for t in trajectories)


def test_deterministic_for_a_seed():
    a, _ = plan_instance(two_walls(), SMALL, seed=5)
    b, _ = plan_instance(two_walls(), SMALL, seed=5)
    c, _ = plan_instance(two_walls(), SMALL, seed=6)
    assert all(np.array_equal(x.control_points, y.control_points) for x, y in zip(a, b, strict=True))
    assert not np.array_equal(a[0].control_points, c[0].control_points)


def test_routes_visit_targets_in_order_and_avoid_inflated_obstacles():
    instance = two_walls()
    waypoints = np.concatenate([instance.start.mean(axis=0)[None], instance.targets.mean(axis=1)])
    roadmap = build_roadmap(instance.workspace, instance.obstacles, waypoints, 0.32, 0.4, 0.7)
    routes = alternative_routes(roadmap, 4, 20.0)
    assert len(routes) >= 2
    for route in routes:
        np.testing.assert_allclose(route.points[[0, *route.leg_ends]], waypoints)
        assert not segments_hit_boxes(route.points[:-1], route.points[1:], inflate(instance.obstacles, 0.32)).any()
        corridor = build_corridor(route, instance.start, instance.workspace, instance.obstacles, 0.27, 0.25, 4.0)
        assert corridor.leg_ends[-1] == len(corridor.boxes) - 1


def test_inner_box_scales_only_axes_wider_than_the_minimum_width():
    pad = np.array([[1.0, 2.0, 0.3], [1.4, 2.4, 0.5]])  # 0.4 x 0.4 x 0.2 m, the start pad's shape
    # the paper's rule: halved above 0.2 m, so the 0.2 m-thick axis stays whole
    np.testing.assert_allclose(inner_box(pad), [[1.1, 2.1, 0.3], [1.3, 2.3, 0.5]])
    np.testing.assert_allclose(inner_box(pad, 0.15), [[1.1, 2.1, 0.35], [1.3, 2.3, 0.45]])
    np.testing.assert_allclose(inner_box(pad, 0.15, 0.25), [[1.15, 2.15, 0.375], [1.25, 2.25, 0.425]])


def test_arrivals_lie_in_the_configured_inner_box():
    instance = two_walls()
    spec = replace(SMALL, inner_min_width=0.1, inner_scale=0.25)
    trajectories, _ = plan_instance(instance, spec, seed=5)
    assert trajectories
    for traj in trajectories:
        steps = np.round(traj.target_times * spec.rate_hz).astype(int)
        for target, position in zip(instance.targets, traj.position[steps], strict=True):
            inner = inner_box(target, 0.1, 0.25)
            assert (position >= inner[0] - 1e-9).all() and (position <= inner[1] + 1e-9).all()


def test_walled_in_target_gives_no_trajectory_and_says_why():
    trajectories, counts = plan_instance(walled_in_target(), SMALL, seed=0)
    assert trajectories == [] and counts["routes_found"] == 0 and counts["trajectories_kept"] == 0


def test_impossible_timing_is_counted_as_infeasible():
    slow = replace(SMALL, duration_range=(0.5, 0.6), t_max=0.6)  # the room cannot be crossed in 0.6 s
    trajectories, counts = plan_instance(two_walls(), slow, seed=0)
    assert trajectories == []
    assert counts["qp_infeasible"] == counts["qp_draws"] > 0


def test_table_round_trip():
    trajectories, _ = plan_instance(two_walls(), SMALL, seed=1)
    back = trajectories_from_table(trajectories_table(trajectories))
    for a, b in zip(trajectories, back, strict=True):
        assert (a.env_id, a.task_id, a.route, a.draw, a.seed) == (b.env_id, b.task_id, b.route, b.draw, b.seed)
        for name in ("durations", "control_points", "target_times", "time", "position", "velocity", "acceleration"):
            np.testing.assert_array_equal(getattr(a, name), getattr(b, name))


@settings(max_examples=12, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10**6), st.integers(0, 6), st.integers(1, 3))
def test_random_instances_never_yield_an_inadmissible_trajectory(seed, n_obstacles, n_targets):
    instance = random_instance(np.random.default_rng(seed), n_obstacles, n_targets)
    trajectories, counts = plan_instance(instance, replace(SMALL, max_trajectories=4), seed=seed)
    assert counts["trajectories_kept"] == len(trajectories)
    _independently_admissible(trajectories, instance, SMALL)


def test_shared_starts_give_every_draw_one_of_n_starts_and_keep_the_draws_and_their_seeds():
    instance, spec = two_walls(), replace(SMALL, shared_starts=2)
    shared, _ = plan_instance(instance, spec, seed=5)
    alone, _ = plan_instance(instance, SMALL, seed=5)
    _independently_admissible(shared, instance, spec)
    starts = {tuple(t.position[0]) for t in shared}
    assert len(starts) == 2 and len(shared) == len(alone)
    # draw i flies from start i mod 2, on every route: the draws of one start share their whole first sample
    start_of = {t.draw % 2: tuple(t.position[0]) for t in shared}
    assert all(tuple(t.position[0]) == start_of[t.draw % 2] for t in shared)
    assert [(t.route, t.timing, t.draw, t.seed) for t in shared] == [(t.route, t.timing, t.draw, t.seed) for t in alone]


def test_inner_boxes_are_each_targets_inner_box_under_the_spec():
    from lvla.crate.plan import inner_boxes

    instance = two_walls()
    spec = replace(SMALL, inner_min_width=0.15, inner_scale=0.25)
    boxes = inner_boxes(instance, spec)
    assert boxes.shape == (len(instance.targets), 2, 3)
    for box, target in zip(boxes, instance.targets, strict=True):
        np.testing.assert_array_equal(box, inner_box(target, 0.15, 0.25))
