"""An admissibility checker written apart from the generator: de Casteljau at 1 kHz, nothing shared.

It reads a trajectory only through its control points and durations (and the 10 Hz samples it
compares against), and the instance only through its boxes.
"""

from __future__ import annotations

import numpy as np

from lvla.crate.model import Instance, Trajectory

RATE = 1000.0  # Hz


def de_casteljau(ctrl: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Points of the Bézier curve with control points ctrl (n+1, 3) at parameters u (K,)."""
    pts = np.repeat(ctrl[None], len(u), axis=0)  # (K, n+1, 3)
    w = u[:, None, None]
    while pts.shape[1] > 1:
        pts = (1 - w) * pts[:, :-1] + w * pts[:, 1:]
    return pts[:, 0]


def hodograph(ctrl: np.ndarray, duration: float) -> np.ndarray:
    """Control points of the time derivative of a Bézier piece of the given duration."""
    n = len(ctrl) - 1
    return n / duration * np.diff(ctrl, axis=0)


def dense(ctrl: np.ndarray, durations: np.ndarray, order: int) -> tuple[np.ndarray, np.ndarray]:
    """(times, values) of the order-th derivative sampled at RATE inside every piece (ends included)."""
    times, values, t0 = [], [], 0.0
    for pts, dq in zip(ctrl, durations, strict=True):
        for _ in range(order):
            pts = hodograph(pts, dq)
        u = np.linspace(0.0, 1.0, max(2, int(np.ceil(dq * RATE)) + 1))
        times.append(t0 + u * dq)
        values.append(de_casteljau(pts, u))
        t0 += dq
    return np.concatenate(times), np.concatenate(values)


def problems(
    traj: Trajectory, instance: Instance, clearance: float, v_max: float, a_max: float, t_max: float
) -> list[str]:
    """Every violated condition of the CRATE Problem (empty when admissible)."""
    ctrl, durations = traj.control_points, traj.durations
    found = []
    t, pos = dense(ctrl, durations, 0)
    lo, hi = instance.workspace[0] + clearance, instance.workspace[1] - clearance
    if ((pos < lo - 1e-9) | (pos > hi + 1e-9)).any():
        found.append("walls")
    for box in instance.obstacles:
        inside = ((pos > box[0] - clearance + 1e-9) & (pos < box[1] + clearance - 1e-9)).all(axis=1)
        if inside.any():
            found.append("obstacle")
    if not ((pos[0] >= instance.start[0] - 1e-9) & (pos[0] <= instance.start[1] + 1e-9)).all():
        found.append("start")
    found += _ordered_reach(t, pos, instance.targets)
    _, vel = dense(ctrl, durations, 1)
    _, acc = dense(ctrl, durations, 2)
    if np.abs(vel).max() > v_max + 1e-6 or np.abs(acc).max() > a_max + 1e-6 or durations.sum() > t_max + 1e-9:
        found.append("dynamics")
    if max(np.abs(vel[[0, -1]]).max(), np.abs(acc[[0, -1]]).max()) > 1e-6:
        found.append("rest")
    found += _continuity(ctrl, durations)
    return found


def _ordered_reach(t: np.ndarray, pos: np.ndarray, targets: np.ndarray) -> list[str]:
    i = 0
    for k, box in enumerate(targets):
        inside = np.flatnonzero(((pos[i:] >= box[0] - 1e-9) & (pos[i:] <= box[1] + 1e-9)).all(axis=1))
        if not len(inside):
            return [f"target {k} not reached in order"]
        i += int(inside[0]) + 1
    last = targets[-1]
    if not ((pos[-1] >= last[0] - 1e-9) & (pos[-1] <= last[1] + 1e-9)).all():
        return ["does not end in the last target"]
    return []


def _continuity(ctrl: np.ndarray, durations: np.ndarray) -> list[str]:
    """Position, velocity and acceleration agree across every knot."""
    for q in range(len(ctrl) - 1):
        a, b = ctrl[q], ctrl[q + 1]
        for _ in range(3):
            if np.abs(a[-1] - b[0]).max() > 1e-6:
                return [f"jump at knot {q}"]
            a, b = hodograph(a, durations[q]), hodograph(b, durations[q + 1])
    return []


def samples_match(traj: Trajectory) -> bool:
    """The stored 10 Hz samples lie on the spline."""
    knots = np.concatenate([[0.0], np.cumsum(traj.durations)])
    for t, p in zip(traj.time, traj.position, strict=True):
        q = min(int(np.searchsorted(knots, t, side="right")) - 1, len(traj.durations) - 1)
        u = np.clip((t - knots[q]) / traj.durations[q], 0, 1)
        if np.abs(de_casteljau(traj.control_points[q], np.array([u]))[0] - p).max() > 1e-9:
            return False
    return True
