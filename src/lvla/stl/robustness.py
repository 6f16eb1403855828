"""Exact discrete-time robust semantics ρ^φ(s, 0), vectorized over trajectories.

The value equals rtamt 0.4.10's offline discrete-time monitor, including what rtamt does
when a window runs past the last sample: a window position beyond the trajectory is
ignored (it contributes -inf to a max and +inf to a min), so ``eventually`` over a window
entirely past the end is -inf and ``always`` is +inf.

Only what ρ at t = 0 needs is computed: the root is evaluated at t = 0 alone, and every
node on the contiguous interval of times its parent asks for (``F[a,b]`` on [lo, hi] needs
its child on [lo+a, hi+b]). Arrays are time-major, shape (times, N), so each operator is a
handful of contiguous numpy operations across all N trajectories at once. Sliding-window
extrema use doubling (O(log w) passes); min and max only select values, so results are
bit-identical to rtamt's. Formulas are spread over threads (numpy releases the GIL).
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

from lvla.stl.parser import parse
from lvla.stl.syntax import Always, And, Eventually, Formula, Implies, Not, Or, Predicate, Until

INF = math.inf
MIN_TRAJECTORIES_PER_THREAD = 256  # below this, thread start-up costs more than it saves


def as_formulas(formulas: Sequence[str | Formula] | str | Formula, signals: Sequence[str]) -> list[Formula]:
    """Parse texts (checking the vocabulary) and pass trees through."""
    if isinstance(formulas, str) or not isinstance(formulas, Sequence):
        formulas = [formulas]  # type: ignore[list-item]
    return [parse(f, signals) if isinstance(f, str) else f for f in formulas]


def check_trajectories(traj: np.ndarray, signals: Sequence[str]) -> np.ndarray:
    """Validate a (N, T, M) trajectory array and return it as float64."""
    traj = np.asarray(traj, dtype=np.float64)
    if traj.ndim != 3 or traj.shape[2] != len(signals) or traj.shape[1] < 1:
        raise ValueError(
            f"trajectories must have shape (N, T>=1, {len(signals)}) for signals {tuple(signals)}, got {traj.shape}"
        )
    return traj


class Evaluator:
    """Evaluates formula nodes on time intervals for a batch of trajectories.

    ``columns`` maps each signal to its values with time on axis 0 (shape (T, N));
    ``semantics`` supplies the operations (exact min/max here, log-sum-exp in
    :mod:`lvla.stl.smooth`). Only the interval logic lives here: which times each node is
    needed at, and that a window position past the last sample holds the neutral element.
    """

    def __init__(self, columns: dict, semantics: ExactSemantics) -> None:
        self.columns, self.sem = columns, semantics
        self.T = next(iter(columns.values())).shape[0]

    def root(self, f: Formula) -> Any:  # a numpy array, or a torch tensor under the smooth semantics
        """ρ at t = 0, shape (N,)."""
        return self.eval(f, 0, 0)[0]

    def eval(self, f: Formula, lo: int, hi: int) -> Any:
        """Values of ``f`` at times lo..hi (0 <= lo <= hi <= T-1), shape (hi-lo+1, N)."""
        sem = self.sem
        match f:
            case Predicate(signal, op, c):
                g = self.columns[signal][lo : hi + 1]
                return g - c if op == ">=" else c - g
            case Not(child):
                return sem.neg(self.eval(child, lo, hi))
            case And(left, right):
                return sem.min2(self.eval(left, lo, hi), self.eval(right, lo, hi))
            case Or(left, right):
                return sem.max2(self.eval(left, lo, hi), self.eval(right, lo, hi))
            case Implies(left, right):
                return sem.max2(sem.neg(self.eval(left, lo, hi)), self.eval(right, lo, hi))
            case Eventually(a, b, child):
                return self.window(child, lo, hi, a, b, "max")
            case Always(a, b, child):
                return self.window(child, lo, hi, a, b, "min")
            case Until(a, b, left, right):
                return self.until(left, right, lo, hi, a, b)
        raise TypeError(f"not an STL formula node: {f!r}")

    def window(self, child: Formula, lo: int, hi: int, a: int, b: int, kind: str) -> Any:
        """max/min over child[t+a .. t+b] for t in lo..hi; positions past the end hold the neutral element."""
        length, width = hi - lo + 1, b - a + 1
        fill = -INF if kind == "max" else INF
        if lo + a > self.T - 1:
            return self.sem.full(self._column(), length, fill)
        values = self.eval(child, lo + a, min(hi + b, self.T - 1))
        values = self.sem.pad(values, length + width - 1, fill)
        return self.sem.window(values, width, length, kind)

    def until(self, left: Formula, right: Formula, lo: int, hi: int, a: int, b: int) -> Any:
        """max over p in [t+a, t+b] of min(ρ2(p), min over q in [t, p-1] of ρ1(q)), as rtamt."""
        length = hi - lo + 1
        if lo + a > self.T - 1:
            return self.sem.full(self._column(), length, -INF)
        end = min(hi + b, self.T - 1)
        phi1 = self.sem.pad(self.eval(left, lo, end), length + b, INF)
        phi2 = self.sem.pad(self.eval(right, lo, end), length + b, -INF)
        return self.sem.until(phi1, phi2, length, a, b)

    def _column(self) -> Any:
        return next(iter(self.columns.values()))


class ExactSemantics:
    """min/max on numpy arrays of shape (times, N): rtamt's discrete-time robust semantics."""

    neg = staticmethod(np.negative)
    min2 = staticmethod(np.minimum)
    max2 = staticmethod(np.maximum)

    @staticmethod
    def full(like: np.ndarray, rows: int, fill: float) -> np.ndarray:
        return np.full((rows, like.shape[1]), fill)

    @staticmethod
    def pad(values: np.ndarray, rows: int, fill: float) -> np.ndarray:
        """Extend along time to ``rows`` with ``fill`` (times past the trajectory's end)."""
        missing = rows - values.shape[0]
        if missing <= 0:
            return values
        return np.concatenate([values, np.full((missing, values.shape[1]), fill)])

    @staticmethod
    def window(values: np.ndarray, width: int, length: int, kind: str) -> np.ndarray:
        return sliding_reduce(values, width, length, np.maximum if kind == "max" else np.minimum)

    @staticmethod
    def until(phi1: np.ndarray, phi2: np.ndarray, length: int, a: int, b: int) -> np.ndarray:
        """φ1 U_[a,b] φ2 at the first ``length`` rows; phi1, phi2 padded to length + b rows."""
        out = np.full((length, phi1.shape[1]), -INF)
        running = np.full((length, phi1.shape[1]), INF)  # min of ρ1 over [t, t+j-1]
        for j in range(b + 1):
            if j >= 1:
                np.minimum(running, phi1[j - 1 : j - 1 + length], out=running)
            if j >= a:
                np.maximum(out, np.minimum(running, phi2[j : j + length]), out=out)
        return out


def sliding_reduce(values: np.ndarray, width: int, length: int, op: np.ufunc) -> np.ndarray:
    """out[i] = op over values[i : i+width] for i < length; values has >= length+width-1 rows."""
    if width == 1:
        return values[:length]
    if length <= 4:  # a few direct reductions beat log2(width) passes over the whole window
        return np.stack([op.reduce(values[i : i + width], axis=0) for i in range(length)])
    span, acc = 1, values
    while 2 * span <= width:  # acc[i] = op over values[i : i + 2*span]
        acc = op(acc[:-span], acc[span:])
        span *= 2
    return op(acc[:length], acc[width - span : width - span + length])


def _columns(traj: np.ndarray, signals: Sequence[str]) -> dict[str, np.ndarray]:
    return {name: np.ascontiguousarray(traj[:, :, m].T) for m, name in enumerate(signals)}


def robustness(
    formulas: Sequence[str | Formula] | str | Formula,
    traj: np.ndarray,
    signals: Sequence[str] = ("x", "y", "z"),
    threads: int | None = None,
) -> np.ndarray:
    """ρ^φ(s, 0) for every trajectory and formula.

    Args:
        formulas: formula texts (rtamt syntax) or trees, length F.
        traj: trajectories, shape (N, T, M); column m is signal ``signals[m]``.
        signals: the signal vocabulary, in column order.
        threads: worker threads over formulas (default: the CPU count when N is large enough).

    Returns:
        float64 array, shape (N, F).
    """
    trees = as_formulas(formulas, signals)
    traj = check_trajectories(traj, signals)
    evaluator = Evaluator(_columns(traj, signals), ExactSemantics())
    out = np.empty((traj.shape[0], len(trees)))
    if threads is None:
        threads = (os.cpu_count() or 1) if traj.shape[0] >= MIN_TRAJECTORIES_PER_THREAD else 1
    threads = max(1, min(threads, len(trees)))

    def run(idx: np.ndarray) -> None:
        for j in idx:
            out[:, j] = evaluator.root(trees[j])

    if threads == 1:
        run(np.arange(len(trees)))
    else:
        with ThreadPoolExecutor(threads) as pool:
            list(pool.map(run, np.array_split(np.arange(len(trees)), threads)))
    return out
