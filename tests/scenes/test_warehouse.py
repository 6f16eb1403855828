"""Generator invariants, determinism, solvability and the errors of lvla.scenes.warehouse."""

from __future__ import annotations

import itertools
from collections import deque
from dataclasses import replace

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from lvla.scenes.model import Obstacle, SceneConfig, Target, Warehouse
from lvla.scenes.solvability import grid_axes, reachable_nodes, unreachable_targets
from lvla.scenes.warehouse import generate_warehouse
from tests.defaults import scene_config
from tests.scenes.helpers import check_invariants, linf_gap

SPEC = scene_config()


def _generate(seed: int, spec: SceneConfig = SPEC, env_id: int = 0) -> Warehouse:
    return generate_warehouse(env_id, spec, np.random.default_rng(seed))


def test_deterministic_for_a_seed():
    assert _generate(7) == _generate(7)
    assert _generate(7) != _generate(8)


def test_deterministic_for_an_rng_state():
    rng = np.random.default_rng(3)
    rng.random(5)
    state = rng.bit_generator.state
    first = generate_warehouse(1, SPEC, rng)
    rng.bit_generator.state = state
    assert generate_warehouse(1, SPEC, rng) == first


def test_env_zero_summary():
    w = _generate(0)
    check_invariants(w, SPEC)
    assert w.env_id == 0 and 7 <= len(w.obstacles) <= 15
    assert w.start_centre.shape == (3,) and w.target_centres.shape == (len(w.targets), 3)
    kinds = {o.kind for o in w.obstacles}
    assert kinds == {"shelf", "crate", "pallet", "table"}
    prefixes = {t.name.split(" the ")[0] for t in w.targets[1:]}
    assert prefixes <= {"the top of", "the front of", "the space above"}


@settings(max_examples=40, suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 2**63 - 1))
def test_invariants_and_solvability_over_seeds(seed):
    w = _generate(seed)
    check_invariants(w, SPEC)
    assert unreachable_targets(w, SPEC.clearance, SPEC.grid_step) == []


@pytest.mark.parametrize(
    "spec",
    [
        scene_config(n_shelves=(4, 4), n_crates=(6, 6), n_pallets=(3, 3), n_tables=(2, 2)),
        scene_config(workspace=(14.0, 10.0, 4.0), clearance=0.4, grid_step=0.2, n_targets=(8, 12)),
        scene_config(grid_step=0.5, min_gap=0.3, n_shelves=(0, 1), n_crates=(6, 8)),
    ],
    ids=["crowded", "big-room", "coarse-grid"],
)
def test_other_specs_hold_the_contract(spec):
    for seed in range(3):
        w = _generate(seed, spec, env_id=seed)
        check_invariants(w, spec)
        assert unreachable_targets(w, spec.clearance, spec.grid_step) == []


def test_shelf_tops_fit_under_the_ceiling():
    for seed in range(10):
        w = _generate(seed)
        tops = [t for t in w.targets if t.name.startswith("the top of")]
        for t in tops:
            shelf = w.obstacles[t.anchor]
            assert shelf.kind == "shelf" and abs(t.lo[2] - shelf.hi[2] - SPEC.clearance) < 1e-9


def _room(obstacles: list[tuple[tuple, tuple]], targets: list[tuple[tuple, tuple]]) -> Warehouse:
    """A hand-made 10 x 8 x 3.2 room: S at the west end, targets as given (ids from 1)."""
    start = ((0.5, 3.8, 0.32), (0.9, 4.2, 0.52))
    obs = tuple(Obstacle(f"c{i} crate", "crate", f"c{i}", (1, 0, 0, 1), lo, hi) for i, (lo, hi) in enumerate(obstacles))
    tgts = [Target(0, "the start pad", -1, *start)]
    tgts += [Target(i + 1, f"t{i}", 0, lo, hi) for i, (lo, hi) in enumerate(targets)]
    return Warehouse(0, (0, 0, 0), (10.0, 8.0, 3.2), obs, *start, tuple(tgts))


EAST_TARGET = ((8.0, 3.7, 1.0), (8.6, 4.3, 1.5))


def test_a_wall_across_the_room_cuts_the_east_target_off():
    wall = ((4.8, 0.0, 0.0), (5.2, 8.0, 3.2))
    assert unreachable_targets(_room([wall], [EAST_TARGET]), 0.32, 0.25) == [1]
    assert unreachable_targets(_room([], [EAST_TARGET]), 0.32, 0.25) == []


@pytest.mark.parametrize(("gap", "reachable"), [(0.5, False), (0.63, False), (0.64, False), (0.7, True), (0.9, True)])
def test_clearance_closes_narrow_gaps(gap, reachable):
    """A partition leaving a gap under the ceiling: passable only if it exceeds 2 x clearance (touching blocks)."""
    wall = ((4.8, 0.0, 0.0), (5.2, 8.0, 3.2 - gap))
    missing = unreachable_targets(_room([wall], [EAST_TARGET]), 0.32, 0.32)  # a node row lies at z = H - clearance
    assert missing == ([] if reachable else [1])


def test_blocked_start_or_target_is_unreachable():
    over_start = ((0.0, 3.0, 0.0), (1.5, 5.0, 0.6))
    assert unreachable_targets(_room([over_start], [EAST_TARGET]), 0.32, 0.25) == [0, 1]
    around_target = ((7.9, 3.6, 0.0), (8.7, 4.4, 1.2))  # 0.2 m below the target: closer than clearance
    assert unreachable_targets(_room([around_target], [EAST_TARGET]), 0.32, 0.25) == [1]


def test_edges_never_jump_over_thin_obstacles():
    """A 0.05 m sheet inflated by a small clearance is thinner than the grid step: edges must still see it."""
    sheet = ((4.98, 0.0, 0.0), (5.03, 8.0, 3.2))
    assert unreachable_targets(_room([sheet], [EAST_TARGET]), 0.05, 0.5) == [1]


def _segment_free(p: np.ndarray, q: np.ndarray, inflated: np.ndarray) -> bool:
    lo, hi = np.minimum(p, q), np.maximum(p, q)
    return not any(np.all((lo < b[1]) & (hi > b[0])) for b in inflated)


def test_matches_a_plain_python_bfs():
    """Reference BFS with a deque and per-edge segment tests, on a coarse grid."""
    clearance, step = SPEC.clearance, 0.5
    for seed in (0, 1):
        w = _generate(seed)
        axes = grid_axes(w, clearance, step)
        inflated = w.obstacle_boxes + np.array([[-clearance - 1e-9] * 3, [clearance + 1e-9] * 3])
        shape = tuple(len(a) for a in axes)

        def point(n, axes=axes):
            return np.array([axes[a][n[a]] for a in range(3)])

        free = {n for n in itertools.product(*map(range, shape)) if _segment_free(point(n), point(n), inflated)}
        start = [n for n in free if np.all(np.abs(point(n) - w.start_centre) <= step)]
        start = [n for n in start if _segment_free(point(n), w.start_centre, inflated)]
        seen, queue = set(start), deque(start)
        while queue:
            n = queue.popleft()
            for a, d in itertools.product(range(3), (-1, 1)):
                m = tuple(n[b] + (d if b == a else 0) for b in range(3))
                if m in free and m not in seen and _segment_free(point(n), point(m), inflated):
                    seen.add(m)
                    queue.append(m)
        reached = reachable_nodes(w, clearance, step)
        assert seen <= {tuple(int(i) for i in n) for n in np.argwhere(reached)}
        assert int(reached.sum()) == len(seen)


def test_huge_clearance_raises_a_clear_error():
    with pytest.raises(ValueError, match="clearance"):
        _generate(0, scene_config(clearance=1.4))


def test_too_few_targets_raises_and_names_fields_to_relax():
    spec = scene_config(clearance=1.0, max_resamples=10)
    with pytest.raises(ValueError, match="max_resamples=10") as info:
        _generate(0, spec)
    assert "n_targets" in str(info.value) and "clearance" in str(info.value)


def test_unreachable_targets_are_named_in_the_error():
    spec = scene_config(grid_step=3.0, max_resamples=5)
    with pytest.raises(ValueError, match="unreachable from S: the ") as info:
        _generate(0, spec)
    assert "grid_step" in str(info.value)


def test_crowded_layout_raises_and_names_fields_to_relax():
    with pytest.raises(ValueError, match="no room for obstacle") as info:
        _generate(0, replace(SPEC, min_gap=3.0, max_resamples=3))
    assert "min_gap" in str(info.value) and "n_crates" in str(info.value)


def test_targets_clear_of_obstacles_by_exactly_checked_gaps():
    w = _generate(11)
    for t in w.targets:
        gaps = [linf_gap(np.array([t.lo, t.hi]), box) for box in w.obstacle_boxes]
        assert min(gaps) >= SPEC.clearance - 1e-9
