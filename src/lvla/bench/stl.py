"""`lvla bench stl`: the vectorized exact monitor against rtamt on the same (trajectory, formula) pairs."""

from __future__ import annotations

import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TypeVar

import numpy as np

from lvla.stl.robustness import robustness
from lvla.stl.rtamt_backend import robustness_rtamt

TARGET_RATIO = 500.0


def synthetic_trajectories(
    n: int, steps: int, ranges: Sequence[tuple[float, float]], rng: np.random.Generator
) -> np.ndarray:
    """Smooth random flights inside the workspace box, shape (n, steps, len(ranges)).

    A damped random acceleration integrated twice, reflected at the box walls: positions
    wander like drone flights, so predicates switch truth value a few times per trajectory.
    """
    lo, hi = np.array(ranges, dtype=float).T
    pos = lo + (hi - lo) * rng.random((n, len(lo)))
    vel = np.zeros_like(pos)
    out = np.empty((n, steps, len(lo)))
    for t in range(steps):
        vel = 0.9 * vel + rng.normal(scale=0.03 * (hi - lo), size=pos.shape)
        pos = pos + 0.1 * vel
        below, above = pos < lo, pos > hi
        pos = np.where(below, 2 * lo - pos, np.where(above, 2 * hi - pos, pos))
        vel = np.where(below | above, -vel, vel)
        out[:, t] = pos
    return out


@dataclass(frozen=True)
class StlBenchResult:
    n_pairs: int
    rtamt_per_s: float
    vectorized_per_s: float
    max_abs_diff: float
    identical: bool
    scale_pairs: int
    scale_per_s: float

    @property
    def ratio(self) -> float:
        return self.vectorized_per_s / self.rtamt_per_s


_T = TypeVar("_T")


def _timed(fn: Callable[..., _T], *args: object) -> tuple[_T, float]:
    start = time.perf_counter()
    out = fn(*args)
    return out, time.perf_counter() - start


def run_stl_bench(
    texts: Sequence[str],
    signals: Sequence[str],
    ranges: Sequence[tuple[float, float]],
    n_formulas: int = 40,
    n_trajectories: int = 100,
    steps: int = 300,
    scale_trajectories: int = 1000,
    seed: int = 0,
) -> StlBenchResult:
    """Time rtamt and the vectorized monitor on the same pairs, then the monitor alone at monitor scale."""
    rng = np.random.default_rng(seed)
    chosen = [texts[i] for i in rng.choice(len(texts), size=min(n_formulas, len(texts)), replace=False)]
    traj = synthetic_trajectories(n_trajectories, steps, ranges, rng)
    ref, t_ref = _timed(robustness_rtamt, chosen, traj, signals)
    ours, t_ours = _timed(robustness, chosen, traj, signals)
    same = (ours == ref) | (np.isinf(ours) & np.isinf(ref) & (np.sign(ours) == np.sign(ref)))
    diff = np.abs(np.where(same, 0.0, ours - ref))
    big = synthetic_trajectories(scale_trajectories, steps, ranges, rng)
    scaled, t_scale = _timed(robustness, list(texts), big, signals)
    return StlBenchResult(
        n_pairs=ref.size,
        rtamt_per_s=ref.size / t_ref,
        vectorized_per_s=ours.size / t_ours,
        max_abs_diff=float(np.nanmax(diff)) if diff.size else 0.0,
        identical=bool(same.all()),
        scale_pairs=scaled.size,
        scale_per_s=scaled.size / t_scale,
    )


def report(result: StlBenchResult, n_formulas: int, n_trajectories: int, steps: int) -> str:
    verdict = "met" if result.ratio >= TARGET_RATIO else "MISSED"
    return "\n".join(
        [
            f"stl bench: {n_formulas} bank formulas x {n_trajectories} trajectories of {steps} steps"
            f" = {result.n_pairs} evaluations of rho at t=0",
            f"  rtamt 0.4.10 offline : {result.rtamt_per_s:12,.0f} evals/s",
            f"  lvla vectorized      : {result.vectorized_per_s:12,.0f} evals/s",
            f"  ratio                : {result.ratio:12,.0f}x  (target >= {TARGET_RATIO:.0f}x: {verdict})",
            f"  values identical     : {'yes' if result.identical else 'NO'} (max |diff| {result.max_abs_diff:.3g})",
            f"  monitor scale        : {result.scale_per_s:12,.0f} evals/s over {result.scale_pairs:,} pairs"
            " (whole bank x synthetic trajectories)",
        ]
    )
