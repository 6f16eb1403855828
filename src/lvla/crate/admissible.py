"""The five admissibility conditions of the CRATE Problem, checked on an emitted trajectory.

Each condition is checked twice: at the delivered samples (10 Hz), and over continuous time by the
convex-hull argument of the Proposition (a Bézier piece lies in the convex hull of its control
points, its derivatives in that of their derivative control points). Free space is checked with
the corridor clearance δ: the drone keeps δ from every obstacle and wall, so it is collision-free
for any body that fits in a δ-box. A trajectory that fails any check is a bug in the generator.
"""

from __future__ import annotations

import numpy as np

from lvla.crate.bezier import derivative_matrix
from lvla.crate.geometry import boxes_overlap_interior, inflate, shrink
from lvla.crate.model import Instance, Trajectory
from lvla.crate.plan import CrateConfig

EXACT = 1e-9  # m: rounding slack for conditions that hold exactly by construction
REST = 1e-6  # m/s, m/s²: speed and acceleration counted as rest


class AdmissibilityError(AssertionError):
    """An emitted trajectory is not admissible: a bug in the generator, never a data problem."""


def _inside(points: np.ndarray, box: np.ndarray, tol: float = EXACT) -> np.ndarray:
    return ((points >= box[0] - tol) & (points <= box[1] + tol)).all(axis=-1)


def _free(points: np.ndarray, walls: np.ndarray, blocked: np.ndarray) -> bool:
    """Points inside the walls and outside the interior of every inflated obstacle."""
    if not _inside(points, walls).all():
        return False
    if len(blocked) == 0:
        return True
    lo, hi = blocked[None, :, 0] + EXACT, blocked[None, :, 1] - EXACT
    return not ((points[:, None] > lo) & (points[:, None] < hi)).all(axis=-1).any()


def _hull_free(ctrl: np.ndarray, walls: np.ndarray, blocked: np.ndarray) -> bool:
    """Each piece's control-point bounding box (which contains its convex hull) is clear."""
    for pts in ctrl:
        box = np.stack([pts.min(axis=0), pts.max(axis=0)])
        if not _inside(box, walls).all():
            return False
        if len(blocked) and boxes_overlap_interior(inflate(box, -EXACT), blocked).any():
            return False
    return True


def _derivative_bounds(traj: Trajectory, order: int) -> float:
    """Largest |derivative control point| of the given order over all pieces (bounds the derivative)."""
    d = traj.control_points.shape[1] - 1
    return max(
        np.abs(derivative_matrix(d, order, dq) @ pts).max()
        for pts, dq in zip(traj.control_points, traj.durations, strict=True)
    )


def violations(traj: Trajectory, instance: Instance, spec: CrateConfig) -> list[str]:
    """Every failed condition, as text; empty when the trajectory is admissible."""
    walls, blocked = shrink(instance.workspace, spec.clearance), inflate(instance.obstacles, spec.clearance)
    out = []
    if not (_free(traj.position, walls, blocked) and _hull_free(traj.control_points, walls, blocked)):
        out.append("1) leaves the free space (clearance δ from obstacles and walls)")
    if not (
        _inside(traj.position[:1], instance.start).all() and np.allclose(traj.position[0], traj.control_points[0, 0])
    ):
        out.append("2) does not start in the start region")
    out += _reach(traj, instance, spec)
    if traj.duration > spec.t_max + EXACT:
        out.append(f"4) duration {traj.duration:.3f} s exceeds T_max")
    for order, limit, name in ((1, spec.qp.v_max, "velocity"), (2, spec.qp.a_max, "acceleration")):
        sampled = np.abs(traj.velocity if order == 1 else traj.acceleration).max()
        if max(sampled, _derivative_bounds(traj, order)) > limit + EXACT:
            out.append(f"4) {name} exceeds its limit {limit}")
    ends = np.abs(np.stack([traj.velocity[[0, -1]], traj.acceleration[[0, -1]]])).max()
    if ends > REST:
        out.append(f"5) not at rest at both ends (max |v|, |a| = {ends:.2e})")
    return out


def _reach(traj: Trajectory, instance: Instance, spec: CrateConfig) -> list[str]:
    """Condition 3 at the samples: τ_1 < ... < τ_ξ = T, and the sample at τ_k lies in G_k."""
    ticks = np.rint(np.asarray(traj.target_times) * spec.rate_hz).astype(int)
    if len(ticks) != len(instance.targets) or (np.diff(ticks) <= 0).any() or ticks[-1] != len(traj.time) - 1:
        return ["3) target times are not strictly increasing and ending at T"]
    hits = [_inside(traj.position[t : t + 1], g).all() for t, g in zip(ticks, instance.targets, strict=True)]
    return [] if all(hits) else [f"3) misses target {hits.index(False)} at its arrival time"]


def check(traj: Trajectory, instance: Instance, spec: CrateConfig) -> None:
    """Raise :class:`AdmissibilityError` naming the trajectory and every failed condition."""
    failed = violations(traj, instance, spec)
    if failed:
        raise AdmissibilityError(
            f"CRATE emitted an inadmissible trajectory (env {traj.env_id}, task {traj.task_id}, route {traj.route}, "
            f"draw {traj.draw}): {'; '.join(failed)}"
        )
