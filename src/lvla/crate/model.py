"""The data of CRATE: a problem instance and a certified trajectory (boxes are (2, 3) arrays [lo, hi], metres).

A leaf module: the trajectories table (:mod:`lvla.crate.tables`) and every reader of it import these
types without the planner.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Instance:
    """A problem instance (Problem "data" of the appendix); boxes are (2, 3) arrays [lo, hi], metres."""

    env_id: int
    task_id: int
    workspace: np.ndarray
    obstacles: np.ndarray  # (n, 2, 3)
    start: np.ndarray  # S
    targets: np.ndarray  # (k, 2, 3), in visiting order


@dataclass(frozen=True)
class Trajectory:
    """One certified demonstration: the spline and its samples at rate_hz."""

    env_id: int
    task_id: int
    route: int
    timing: int
    draw: int
    seed: int
    durations: np.ndarray  # (M,)
    control_points: np.ndarray  # (M, d+1, 3)
    target_times: np.ndarray  # (k,) τ_k, on the sample grid
    time: np.ndarray  # (K,)
    position: np.ndarray  # (K, 3)
    velocity: np.ndarray
    acceleration: np.ndarray

    @property
    def duration(self) -> float:
        return float(self.durations.sum())
