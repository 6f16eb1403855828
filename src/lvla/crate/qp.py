"""The per-axis Bézier QP of one corridor at one timing, solved with OSQP.

Variables: the control points of one axis, x[q*(d+1) + i] = c_{q,i}. Objective (OSQP's
½xᵀPx + qᵀx, doubled): Σ_q Δ_q^{-7} x_qᵀ DᵀḠD x_q + λ Σ_q (β_{1/2}ᵀ x_q - α_q)². Constraints:

* equalities: c_{1,0} = s_0; rest at both ends (the first two derivative control points at t = 0
  and t = T are zero); continuity of derivatives 0..3 at every knot,
  Δ_q^{-o}(∇^o x_q)_{d-o} = Δ_{q+1}^{-o}(∇^o x_{q+1})_0;
* inequalities: every control point in B_q (the corridor boxes lie inside the walls already), the
  end point of the box where target k is reached in the inner target box G̃_k;
  |x_{q,i+1} - x_{q,i}| <= v_max Δ_q / d and |∇²x_q| <= a_max Δ_q² / (d(d-1)): the velocity and
  acceleration control points within the limits, hence the whole derivative (convex hull).

Exact feasibility, not "nearly": the equalities are eliminated, x = s_0·1 + N z with N an
orthonormal basis of their null space (a constant trajectory at s_0 satisfies them all), so they
hold to rounding error whatever OSQP returns. The inequalities are solved tightened by a margin
(boxes shrunk by ``box_margin``, limits scaled by 1 - ``limit_margin``) and a solution is accepted
only if it satisfies the original inequalities; ADMM's residual is absorbed by the margin.

P and A depend on the timing only; the attractors α (linear term), s_0 and the per-axis boxes
(bounds) change per draw and axis. So one OSQP set-up (one KKT factorization) serves all three
axes of every draw that shares the timing: :meth:`CorridorQP.solve` only calls ``update``.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import comb
from typing import Any

import numpy as np
import osqp
import scipy.sparse as sp
from scipy.linalg import null_space

from lvla.crate.bezier import midpoint_weights, snap_matrix


@dataclass(frozen=True)
class QPConfig:
    """Dynamics limits, objective weight and solver tolerances."""

    degree: int
    attractor_weight: float  # λ
    v_max: float  # m/s, per axis
    a_max: float  # m/s², per axis
    eps: float  # OSQP eps_abs = eps_rel of the first, fast attempt (polishing makes it exact)
    eps_retry: float  # a draw whose fast solution misses the margin is solved again this tightly
    max_iter: int
    box_margin: float  # m: boxes are shrunk by this for the solve
    limit_margin: float  # relative: v_max and a_max are scaled by 1 - this for the solve

    @classmethod
    def from_params(cls, crate: Any) -> QPConfig:
        """From the ``crate`` params section: its limits and weight, and the tolerances of ``crate.solver``."""
        s = crate.solver
        return cls(crate.degree, crate.attractor_weight, crate.v_max, crate.a_max, s.eps, s.eps_retry, s.max_iter,
                   s.box_margin, s.limit_margin)  # fmt: skip


def _diff_row(d: int, order: int, at_end: bool) -> np.ndarray:
    """Coefficients over one segment's d+1 control points of (∇^o x)_{d-o} (end) or (∇^o x)_0 (start)."""
    row = np.zeros(d + 1)
    first = d - order if at_end else 0
    for k in range(order + 1):
        row[first + k] = (-1) ** (order - k) * comb(order, k)
    return row


def equality_matrix(n_seg: int, d: int, durations: np.ndarray) -> np.ndarray:
    """Start (1 row), rest at both ends (4 rows), continuity of orders 0..3 at every knot (4 per knot)."""
    n = n_seg * (d + 1)
    start = np.zeros(n)
    start[0] = 1.0
    rows = [start]
    for order in (1, 2):  # rest at t = 0 and t = T: the derivative control points at the ends are zero
        head, tail = np.zeros(n), np.zeros(n)
        head[: d + 1] = _diff_row(d, order, at_end=False)
        tail[n - d - 1 :] = _diff_row(d, order, at_end=True)
        rows += [head, tail]
    for q in range(n_seg - 1):
        ref = 0.5 * (durations[q] + durations[q + 1])  # row scaling keeps entries near 1
        here, there = slice(q * (d + 1), (q + 1) * (d + 1)), slice((q + 1) * (d + 1), (q + 2) * (d + 1))
        for order in range(4):
            row = np.zeros(n)
            row[here] = (ref / durations[q]) ** order * _diff_row(d, order, True)
            row[there] = -((ref / durations[q + 1]) ** order) * _diff_row(d, order, False)
            rows.append(row)
    return np.array(rows)


def inequality_matrix(n_seg: int, d: int) -> np.ndarray:
    """Control points (identity), then first and second differences inside every segment."""
    diffs = [np.kron(np.eye(n_seg), np.diff(np.eye(d + 1), n=k, axis=0)) for k in (1, 2)]
    return np.vstack([np.eye(n_seg * (d + 1)), *diffs])


class CorridorQP:
    """One OSQP problem for a corridor and a timing, reused for every axis and draw."""

    def __init__(
        self, boxes: np.ndarray, reach: dict[int, np.ndarray], durations: np.ndarray, settings: QPConfig
    ) -> None:
        """``boxes`` (M, 2, 3); ``reach``: box index -> inner target box (2, 3) its end point must lie in."""
        self.s, d, m = settings, settings.degree, len(boxes)
        self.d, self.m, self.durations = d, m, np.asarray(durations, dtype=float)
        self.mid = midpoint_weights(d)
        n = m * (d + 1)
        snap = sp.block_diag([snap_matrix(d, dq) for dq in self.durations]).toarray()
        self.P = 2.0 * (snap + settings.attractor_weight * np.kron(np.eye(m), np.outer(self.mid, self.mid)))
        self.A_eq = equality_matrix(m, d, self.durations)
        self.N = null_space(self.A_eq)  # x = s0 * 1 + N z satisfies every equality
        self.A_in = inequality_matrix(m, d)
        self.lo, self.hi = self._bounds(boxes, reach)  # original (n, 3) control-point bounds
        vel = settings.v_max * self.durations / d
        acc = settings.a_max * self.durations**2 / (d * (d - 1))
        self.limits = np.concatenate([np.repeat(vel, d), np.repeat(acc, d - 1)])
        reduced = self.A_in @ self.N
        self.rows = np.flatnonzero(np.abs(reduced).max(axis=1) > 1e-12)  # rows on free quantities only
        self.Pz = sp.csc_matrix(np.triu(self.N.T @ self.P @ self.N))
        self.Az = sp.csc_matrix(reduced[self.rows])
        self.n = n
        self.solver = self._new_solver()
        self._warm: dict[int, tuple[np.ndarray, np.ndarray]] = {}  # axis -> last (x, y): the next draw starts there

    def _osqp_settings(self) -> dict:
        s = self.s
        return {"verbose": False, "eps_abs": s.eps, "eps_rel": s.eps, "max_iter": s.max_iter, "polish": True}

    def _new_solver(self) -> osqp.OSQP:
        """Set up OSQP (scaling and the KKT factorization) for this corridor and timing."""
        solver = osqp.OSQP()
        lo, hi = self._reduced_bounds(0, np.zeros(3))
        solver.setup(self.Pz, np.zeros(self.N.shape[1]), self.Az, lo, hi, **self._osqp_settings())
        return solver

    def _bounds(self, boxes: np.ndarray, reach: dict[int, np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        """Per-variable box bounds, shape (M*(d+1), 3); reach points intersected with their target."""
        lo = np.repeat(boxes[:, 0, :], self.d + 1, axis=0)
        hi = np.repeat(boxes[:, 1, :], self.d + 1, axis=0)
        for q, target in reach.items():
            k = q * (self.d + 1) + self.d
            lo[k], hi[k] = np.maximum(lo[k], target[0]), np.minimum(hi[k], target[1])
        if (lo > hi).any():
            raise ValueError("a target's inner box does not meet the corridor box where it is reached")
        return lo, hi

    def _original_bounds(self, axis: int) -> tuple[np.ndarray, np.ndarray]:
        """(l, u) of the inequality rows A_in x for one axis, untightened."""
        return (np.concatenate([self.lo[:, axis], -self.limits]), np.concatenate([self.hi[:, axis], self.limits]))

    def _reduced_bounds(self, axis: int, start: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Tightened bounds on A_in N z: the box rows shift by s0 (A_in 1 is 1 there, 0 on differences)."""
        lo, hi = self._original_bounds(axis)
        n, margin = self.n, self.s.box_margin
        shift = np.concatenate([np.full(n, start[axis]), np.zeros(len(self.limits))])
        lo = np.concatenate([lo[:n] + margin, lo[n:] * (1 - self.s.limit_margin)]) - shift
        hi = np.concatenate([hi[:n] - margin, hi[n:] * (1 - self.s.limit_margin)]) - shift
        lo, hi = lo[self.rows], hi[self.rows]
        return np.ascontiguousarray(np.minimum(lo, hi)), np.ascontiguousarray(hi)

    def linear_term(self, start: np.ndarray, attractors: np.ndarray, axis: int) -> np.ndarray:
        """Nᵀ(P 1 s0 + q) with q = -2λ Σ_q α_q β_{1/2}: the reduced linear term for one axis."""
        q = -2.0 * self.s.attractor_weight * np.kron(attractors[:, axis], self.mid)
        return np.ascontiguousarray(self.N.T @ (self.P @ np.full(self.n, start[axis]) + q))

    def solve(self, start: np.ndarray, attractors: np.ndarray) -> tuple[np.ndarray | None, str]:
        """Control points (M, d+1, 3) for one draw, or None and why ("infeasible" | "inaccurate").

        Reuses the factorization, and starts each axis from the previous draw's solution of that axis
        (draws of one timing differ only in α and s_0, so their solutions are close).
        """
        return self._solve_with(self.solver, start, attractors, self._warm)

    def solve_fresh(self, start: np.ndarray, attractors: np.ndarray) -> tuple[np.ndarray | None, str]:
        """The same draw after a new OSQP set-up, cold: the benchmark's no-reuse baseline."""
        return self._solve_with(self._new_solver(), start, attractors, None)

    def _solve_with(
        self, solver: osqp.OSQP, start: np.ndarray, attractors: np.ndarray, warm: dict | None
    ) -> tuple[np.ndarray | None, str]:
        out = np.empty((self.n, 3))
        for axis in range(3):
            lo, hi = self._reduced_bounds(axis, start)
            if (lo > hi).any():  # a box thinner than twice the margin on this axis
                return None, "infeasible"
            # OSQP reads the raw buffers: non-contiguous arrays give silently wrong answers.
            solver.update(q=self.linear_term(start, attractors, axis), l=lo, u=hi)
            x, status = self._attempt(solver, start, axis, warm, self.s.eps)
            if status == "inaccurate":  # the fast solve missed the margin: once more, tightly
                x, status = self._attempt(solver, start, axis, warm, self.s.eps_retry)
                solver.update_settings(eps_abs=self.s.eps, eps_rel=self.s.eps)
            if x is None:
                return None, status
            out[:, axis] = x
        return out.reshape(self.m, self.d + 1, 3), "solved"

    def _attempt(
        self, solver: osqp.OSQP, start: np.ndarray, axis: int, warm: dict | None, eps: float
    ) -> tuple[np.ndarray | None, str]:
        """One OSQP solve of one axis at tolerance ``eps``; the control points if they meet the original bounds."""
        if eps != self.s.eps:
            solver.update_settings(eps_abs=eps, eps_rel=eps)
        if warm is not None and axis in warm:
            solver.warm_start(x=warm[axis][0], y=warm[axis][1])
        result = solver.solve(raise_error=False)  # a failed solve is a status to count, not an exception
        if "infeasible" in result.info.status:
            return None, "infeasible"
        if result.x is None or not np.isfinite(result.x).all():
            return None, "inaccurate"
        if warm is not None:
            warm[axis] = (result.x.copy(), result.y.copy())
        x = start[axis] + self.N @ result.x
        l_orig, u_orig = self._original_bounds(axis)
        ax = self.A_in @ x
        if (ax < l_orig - 1e-9).any() or (ax > u_orig + 1e-9).any():
            return None, "inaccurate"  # ADMM's residual exceeded the margin
        return x, "solved"
