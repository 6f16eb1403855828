"""Hand-built and random CRATE instances for the tests."""

from __future__ import annotations

import numpy as np

from lvla.crate.plan import Instance
from tests.defaults import crate_config

WORKSPACE = np.array([[0.0, 0.0, 0.0], [10.0, 8.0, 3.2]])
WALLS = np.array(
    [
        [[3.0, 0.0, 0.0], [3.6, 5.0, 2.2]],
        [[6.0, 3.0, 0.0], [6.6, 8.0, 2.2]],
        [[1.5, 5.0, 0.0], [2.3, 5.8, 0.8]],
        [[8.0, 1.0, 0.0], [9.0, 2.0, 0.75]],
    ]
)
START = np.array([[0.6, 0.6, 0.32], [1.0, 1.0, 0.52]])
TARGET_A = np.array([[4.5, 6.5, 1.0], [5.1, 7.1, 1.5]])
TARGET_B = np.array([[8.2, 1.2, 1.2], [8.8, 1.8, 1.7]])

# Small and quick: a few routes and draws per instance.
SMALL = crate_config(n_routes=2, timings_per_route=2, draws_per_timing=2, max_trajectories=8)


def two_walls() -> Instance:
    """A zig-zag between two walls, then a second target across the room."""
    return Instance(0, 1, WORKSPACE, WALLS, START, np.stack([TARGET_A, TARGET_B]))


def walled_in_target() -> Instance:
    """The target sits inside a closed box of obstacles: no route exists."""
    cage = [
        [[4.0, 4.0, 0.0], [6.0, 4.3, 3.2]],
        [[4.0, 5.7, 0.0], [6.0, 6.0, 3.2]],
        [[4.0, 4.0, 0.0], [4.3, 6.0, 3.2]],
        [[5.7, 4.0, 0.0], [6.0, 6.0, 3.2]],
    ]
    target = np.array([[4.8, 4.8, 1.0], [5.2, 5.2, 1.4]])
    return Instance(0, 0, WORKSPACE, np.array(cage), START, target[None])


def random_instance(rng: np.random.Generator, n_obstacles: int, n_targets: int) -> Instance:
    """Random floor-standing boxes; start and targets kept clear of them (rejection sampled)."""
    obstacles: list[np.ndarray] = []
    while len(obstacles) < n_obstacles:
        lo = np.array([rng.uniform(1.5, 8.5), rng.uniform(1.5, 6.5), 0.0])
        box = np.stack([lo, lo + [rng.uniform(0.3, 1.5), rng.uniform(0.3, 1.5), rng.uniform(0.5, 2.5)]])
        box[1] = np.minimum(box[1], WORKSPACE[1] - 0.8)
        obstacles.append(box)
    obstacles_arr = np.array(obstacles)
    targets: list[np.ndarray] = []
    while len(targets) < n_targets:
        centre = rng.uniform([0.8, 0.8, 0.8], [9.2, 7.2, 2.4])
        box = np.stack([centre - [0.3, 0.3, 0.25], centre + [0.3, 0.3, 0.25]])
        clear = all(((box[0] >= o[1] + 0.33) | (box[1] <= o[0] - 0.33)).any() for o in obstacles_arr)
        if clear and all(np.linalg.norm(centre - t.mean(axis=0)) > 1.0 for t in targets):
            targets.append(box)
    start_clear = all(((START[0] >= o[1] + 0.33) | (START[1] <= o[0] - 0.33)).any() for o in obstacles_arr)
    obstacles_arr = obstacles_arr if start_clear else obstacles_arr[:0]
    return Instance(0, 0, WORKSPACE, obstacles_arr.reshape(-1, 2, 3), START, np.array(targets))
