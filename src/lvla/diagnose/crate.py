"""`lvla diagnose crate`: how exactly CRATE's QPs were solved, and how far two crate outputs lie apart.

A demonstration is the optimum of its corridor's QP that meets the original bounds (:mod:`lvla.crate.qp`).
:func:`solve_statuses` plans the instances again in this process with every axis solve recorded: its outcome,
its active constraints and its KKT stationarity residual (0 at the exact optimum, rounding otherwise).
:func:`compare` gives, trajectory by trajectory, the largest position difference of two crate outputs (e.g. the
same stage run on two machines, or under two ``OPENBLAS_CORETYPE`` values).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator, Sequence
from contextlib import contextmanager

import numpy as np

from lvla.crate.generate import plan_and_check
from lvla.crate.model import Instance
from lvla.crate.plan import CrateConfig
from lvla.crate.qp import AxisResult, CorridorQP
from lvla.errors import ArtifactError

THRESHOLDS_M = (1e-9, 1e-6, 1e-3)


@contextmanager
def _recorded_solves(log: list[AxisResult]) -> Iterator[None]:
    """Every axis solve of a :class:`CorridorQP` in this process appends its :class:`AxisResult` to ``log``.

    Wraps the method from outside, so that the diagnosis runs the stage's own code unchanged."""
    original = CorridorQP._solve_axis

    def solve_axis(self, *args, **kwargs):
        result = original(self, *args, **kwargs)
        log.append(result)
        return result

    CorridorQP._solve_axis = solve_axis
    try:
        yield
    finally:
        CorridorQP._solve_axis = original


def solve_statuses(instances: Sequence[Instance], spec: CrateConfig, seed: int) -> dict:
    """Plan and certify ``instances`` as the crate stage does (one process) and count every axis solve's outcome,
    with the median active constraints and the largest KKT stationarity residual of the solved ones."""
    log: list[AxisResult] = []
    kept = 0
    with _recorded_solves(log):
        for instance in instances:
            kept += len(plan_and_check((instance, spec, seed))[0])
    solved = [r for r in log if r.status == "solved"]
    return {
        "instances": len(instances),
        "trajectories": kept,
        "solves": len(log),
        "by_status": dict(Counter(r.status for r in log).most_common()),
        "median_active": float(np.median([r.active for r in solved])) if solved else 0.0,
        "max_stationarity": max((r.stationarity for r in solved), default=0.0),
    }


def compare(a: dict[int, np.ndarray], b: dict[int, np.ndarray]) -> dict:
    """Per trajectory id, max |Δ position| (m) between two crate outputs ``{traj_id: (T, 3)}``: how many differ by
    more than each of :data:`THRESHOLDS_M`, the median and the largest difference."""
    if a.keys() != b.keys():
        only = sorted(a.keys() ^ b.keys())
        raise ArtifactError(
            f"the two crate outputs hold different trajectories ({len(only)} ids in one only, e.g. "
            f"{only[:5]}); compare outputs of the same params"
        )
    shapes = [k for k in a if a[k].shape != b[k].shape]
    if shapes:
        raise ArtifactError(
            f"trajectories {shapes[:5]} have different lengths in the two outputs: compare outputs of the same params"
        )
    diff = np.array([float(np.abs(a[k] - b[k]).max()) if a[k].size else 0.0 for k in sorted(a)])
    return {
        "trajectories": len(diff),
        "max_m": float(diff.max()) if len(diff) else 0.0,
        "median_m": float(np.median(diff)) if len(diff) else 0.0,
        "differing_by_more_than": {f"{t:g}": int((diff > t).sum()) for t in THRESHOLDS_M},
    }


def status_lines(r: dict) -> list[str]:
    lines = [
        f"crate QPs: {r['solves']} axis solves over {r['instances']} instances, {r['trajectories']} trajectories "
        f"kept; solved ones: median {r['median_active']:.0f} active constraints, largest KKT stationarity "
        f"residual {r['max_stationarity']:.1e} (relative)"
    ]
    lines += [f"  {n:6d} ({100 * n / max(r['solves'], 1):5.1f} %)  {key}" for key, n in r["by_status"].items()]
    return lines


def compare_lines(r: dict) -> list[str]:
    over = ", ".join(f"> {t} m: {n}" for t, n in r["differing_by_more_than"].items())
    return [
        f"crate outputs compared: {r['trajectories']} trajectories; max |Δ position| {r['max_m']:.3g} m, "
        f"median {r['median_m']:.3g} m; trajectories differing {over}"
    ]
