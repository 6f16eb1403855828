"""The per-axis Bézier QP of one corridor at one timing, solved to its exact optimum.

Variables: the control points of one axis, x[q*(d+1) + i] = c_{q,i}. Objective (½xᵀPx + qᵀx,
doubled): Σ_q Δ_q^{-7} x_qᵀ DᵀḠD x_q + λ Σ_q (β_{1/2}ᵀ x_q - α_q)². Constraints:

* equalities: c_{1,0} = s_0; rest at both ends (the first two derivative control points at t = 0
  and t = T are zero); continuity of derivatives 0..3 at every knot,
  Δ_q^{-o}(∇^o x_q)_{d-o} = Δ_{q+1}^{-o}(∇^o x_{q+1})_0;
* inequalities: every control point in B_q (the corridor boxes lie inside the walls already), the
  end point of the box where target k is reached in the inner target box G̃_k;
  |x_{q,i+1} - x_{q,i}| <= v_max Δ_q / d and |∇²x_q| <= a_max Δ_q² / (d(d-1)): the velocity and
  acceleration control points within the limits, hence the whole derivative (convex hull).

Exact feasibility, not "nearly": the equalities are eliminated, x = s_0·1 + N z with N an
orthonormal basis of their null space (a constant trajectory at s_0 satisfies them all), so they
hold to rounding error. The inequalities are solved tightened by a margin (boxes shrunk by
``box_margin``, limits scaled by 1 - ``limit_margin``) and a solution is accepted only if it
satisfies the original inequalities, so rounding can never leave a certified trajectory outside.

Exact optimality, not an iterate: the reduced problem is small and dense (tens of variables) and
strictly convex (the attractor term makes G = NᵀPN positive definite), so it is solved with a dual
active-set method (DAQP, MIT-licensed), which ends at the optimum with its active set.
The paper names OSQP. On these QPs G's condition number reaches 3e10 (the snap weight grows as Δ⁻⁷
on short segments), and at the tolerances that keep CRATE fast OSQP returned ADMM iterates up to
0.7 m from the optimum, which moved with the last bits of the BLAS kernel (README, "Another CPU").

G depends on the timing only; the attractors α (linear term), s_0 and the per-axis boxes (bounds)
change per draw and axis. So one DAQP workspace (G's Cholesky factor and the constraints transformed by
it) is set up per timing and serves all three axes of every draw that shares it: :meth:`CorridorQP.solve`
only updates the linear term and the bounds.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import comb
from typing import Any

import daqp
import numpy as np
import scipy.sparse as sp
from scipy.linalg import null_space

from lvla.crate.bezier import midpoint_weights, snap_matrix


@dataclass(frozen=True)
class QPConfig:
    """Dynamics limits, objective weight and the margins of the solve."""

    degree: int
    attractor_weight: float  # λ
    v_max: float  # m/s, per axis
    a_max: float  # m/s², per axis
    box_margin: float  # m: boxes are shrunk by this for the solve
    limit_margin: float  # relative: v_max and a_max are scaled by 1 - this for the solve

    @classmethod
    def from_params(cls, crate: Any) -> QPConfig:
        """From the ``crate`` params section: its limits and weight, and the margins of ``crate.solver``."""
        s = crate.solver
        return cls(crate.degree, crate.attractor_weight, crate.v_max, crate.a_max, s.box_margin, s.limit_margin)


@dataclass(frozen=True)
class AxisResult:
    """One axis's solve: the control points (or None) and how the optimum was certified."""

    x: np.ndarray | None  # (M*(d+1),) control points of this axis; None unless status is "solved"
    # "solved" | "infeasible" | "inaccurate": DAQP stopped without a certified optimum (cycling, its
    # iteration limit) or its optimum misses an original bound
    status: str
    active: int  # constraints active at the optimum
    stationarity: float  # ‖Gz + g + A_zᵀλ‖∞ over the largest of 1, ‖Gz‖∞, ‖g‖∞, ‖A_zᵀλ‖∞: 0 at the optimum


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


DAQP_SOLVED, DAQP_INFEASIBLE = 1, -1  # DAQP exit flags; any other flag is a failed solve of the draw
DAQP_INEQUALITY, DAQP_EQUALITY = 0, 5  # DAQP constraint senses
DAQP_FREE = 1e30  # DAQP reads a bound this large as none
# No proximal regularisation: G is positive definite, and the optimum must be the QP's own.
DAQP_SETTINGS = {"eps_prox": 0.0}


def constraint_senses(lo: np.ndarray, hi: np.ndarray) -> np.ndarray:
    """DAQP's sense of each row of lo <= A z <= hi: an equality where the two bounds meet."""
    return np.where(lo == hi, DAQP_EQUALITY, DAQP_INEQUALITY).astype(np.int32)


class CorridorQP:
    """One QP for a corridor and a timing, factorized once and reused for every axis and draw."""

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
        self.Az = reduced[self.rows]
        self.G = self.N.T @ self.P @ self.N
        self.G = 0.5 * (self.G + self.G.T)  # symmetric to the last bit, as the factorization assumes
        self.n = n
        self.model = self._workspace()

    def _workspace(self) -> daqp.Model:
        """The one DAQP set-up (G's factorization) of this corridor and timing."""
        free = np.full(len(self.Az), DAQP_FREE)  # the bounds come with each solve; set-up factorizes only
        model = daqp.Model()
        model.settings = DAQP_SETTINGS
        flag, _ = model.setup(self.G, np.zeros(len(self.G)), self.Az, free, -free, constraint_senses(-free, free))
        if flag < 0:  # G is positive definite by construction: a failure here is a bug, not a bad draw
            raise ValueError(f"DAQP could not set up the reduced QP (exit flag {flag})")
        return model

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
        """Tightened bounds on A_in N z: the box rows shift by s0 (A_in 1 is 1 there, 0 on differences).

        Where a bound is thinner than twice the margin, the tightened pair collapses to its upper end (an
        equality), which still lies inside the original bound while it is at least one margin wide.
        """
        lo, hi = self._original_bounds(axis)
        n, margin = self.n, self.s.box_margin
        shift = np.concatenate([np.full(n, start[axis]), np.zeros(len(self.limits))])
        lo = np.concatenate([lo[:n] + margin, lo[n:] * (1 - self.s.limit_margin)]) - shift
        hi = np.concatenate([hi[:n] - margin, hi[n:] * (1 - self.s.limit_margin)]) - shift
        lo, hi = lo[self.rows], hi[self.rows]
        return np.minimum(lo, hi), hi

    def linear_term(self, start: np.ndarray, attractors: np.ndarray, axis: int) -> np.ndarray:
        """g = Nᵀ(P 1 s0 + q) with q = -2λ Σ_q α_q β_{1/2}: the reduced linear term for one axis."""
        q = -2.0 * self.s.attractor_weight * np.kron(attractors[:, axis], self.mid)
        return self.N.T @ (self.P @ np.full(self.n, start[axis]) + q)

    def solve(self, start: np.ndarray, attractors: np.ndarray) -> tuple[np.ndarray | None, str]:
        """Control points (M, d+1, 3) for one draw, or None and why ("infeasible" | "inaccurate").

        Every axis reuses this timing's workspace.
        """
        return self._solve_draw(start, attractors, factorized=True)

    def solve_fresh(self, start: np.ndarray, attractors: np.ndarray) -> tuple[np.ndarray | None, str]:
        """The same draw with a new DAQP set-up for every axis: the benchmark's no-reuse baseline."""
        return self._solve_draw(start, attractors, factorized=False)

    def _solve_draw(self, start: np.ndarray, attractors: np.ndarray, factorized: bool) -> tuple[np.ndarray | None, str]:
        out = np.empty((self.n, 3))
        for axis in range(3):
            result = self._solve_axis(start, attractors, axis, factorized)
            if result.x is None:
                return None, result.status
            out[:, axis] = result.x
        return out.reshape(self.m, self.d + 1, 3), "solved"

    def _solve_axis(self, start: np.ndarray, attractors: np.ndarray, axis: int, factorized: bool) -> AxisResult:
        """min ½zᵀGz + gᵀz on the tightened bounds; the control points if they meet the original ones."""
        lo, hi = self._reduced_bounds(axis, start)
        g = self.linear_term(start, attractors, axis)
        sense = constraint_senses(lo, hi)
        if factorized:
            self.model.update(f=g, bupper=hi, blower=lo, sense=sense)
            z, _, flag, info = self.model.solve()
        else:
            z, _, flag, info = daqp.solve(self.G, g, self.Az, hi, lo, sense, **DAQP_SETTINGS)
        if flag != DAQP_SOLVED:
            return AxisResult(None, "infeasible" if flag == DAQP_INFEASIBLE else "inaccurate", 0, float("nan"))
        lam = info["lam"]
        gz, a_lam = self.G @ z, self.Az.T @ lam
        scale = max(1.0, np.abs(gz).max(), np.abs(g).max(), np.abs(a_lam).max())  # the relative dual residual
        stationarity = float(np.abs(gz + g + a_lam).max() / scale)
        active = int(np.count_nonzero(lam))
        x = start[axis] + self.N @ z
        l_orig, u_orig = self._original_bounds(axis)
        ax = self.A_in @ x
        if (ax < l_orig - 1e-9).any() or (ax > u_orig + 1e-9).any():
            return AxisResult(None, "inaccurate", active, stationarity)
        return AxisResult(x, "solved", active, stationarity)
