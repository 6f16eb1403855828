"""Small hand-built warehouses for the simulator tests."""

from __future__ import annotations

import numpy as np

from lvla.scenes.model import Obstacle, Target, Warehouse

RED = (0.85, 0.1, 0.1, 1.0)
START = ((0.8, 3.8, 1.3), (1.2, 4.2, 1.5))


def one_box(lo: tuple = (3.0, 3.0, 0.0), hi: tuple = (4.0, 5.0, 2.5), rgba: tuple = RED) -> Warehouse:
    """A 10 x 8 x 3.2 room with a single red box in front of a drone that starts at x ≈ 1 facing +x."""
    box = Obstacle("red crate", "crate", "red", rgba, lo, hi)
    pad = Target(0, "the start pad", -1, START[0], START[1])
    goal = Target(1, "the front of the red crate", 0, (2.2, 3.7, 1.0), (2.6, 4.3, 1.5))
    return Warehouse(0, (0.0, 0.0, 0.0), (10.0, 8.0, 3.2), (box,), START[0], START[1], (pad, goal))


def empty() -> Warehouse:
    pad = Target(0, "the start pad", -1, START[0], START[1])
    return Warehouse(0, (0.0, 0.0, 0.0), (10.0, 8.0, 3.2), (), START[0], START[1], (pad,))


def line(start: np.ndarray, step: np.ndarray, n: int) -> np.ndarray:
    """n actions start + step, start + 2 step, ... as one (1, n, 3) chunk."""
    return (np.asarray(start) + np.outer(np.arange(1, n + 1), step))[None]
