"""`lvla diagnose crate`: how exactly CRATE's QPs were solved, and how far two crate outputs lie apart.

A demonstration is an OSQP solution that meets the corridor's original bounds (:mod:`lvla.crate.qp`). Only a
polished solution is the QP's optimum to rounding; an unpolished one is the ADMM iterate at
``crate.solver.eps``, which anything that changes the last bits of the inputs moves (another BLAS kernel on
another CPU, for instance). :func:`solve_statuses` plans the instances again in this process with every
``OSQP.solve`` recorded, and :func:`compare` gives, trajectory by trajectory, the largest position difference
of two crate outputs (e.g. the same stage run on two machines, or under two ``OPENBLAS_CORETYPE`` values).
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterator, Sequence
from contextlib import contextmanager

import numpy as np
import osqp

from lvla.crate.generate import plan_and_check
from lvla.crate.model import Instance
from lvla.crate.plan import CrateConfig
from lvla.errors import ArtifactError

# OSQP's osqp_polish_status_type
POLISH = {1: "polished", 2: "no active constraint (not polished)", 0: "not polished", -1: "polish failed",
          -2: "polish failed (linear system)"}  # fmt: skip
THRESHOLDS_M = (1e-9, 1e-6, 1e-3)


@contextmanager
def _recorded_solves(log: list[tuple[str, int, int]]) -> Iterator[None]:
    """Every ``OSQP.solve`` in this process appends (status, polish status, iterations) to ``log``.

    Wraps the solver class from outside, so that the diagnosis runs the stage's own code unchanged."""
    original = osqp.OSQP.solve

    def solve(self, *args, **kwargs):
        result = original(self, *args, **kwargs)
        log.append((str(result.info.status), int(result.info.status_polish), int(result.info.iter)))
        return result

    osqp.OSQP.solve = solve
    try:
        yield
    finally:
        osqp.OSQP.solve = original


def solve_statuses(instances: Sequence[Instance], spec: CrateConfig, seed: int) -> dict:
    """Plan and certify ``instances`` as the crate stage does (one process) and count every axis solve's OSQP
    status and polish outcome, with the iterations and how many reached ``max_iter``."""
    log: list[tuple[str, int, int]] = []
    kept = 0
    with _recorded_solves(log):
        for instance in instances:
            kept += len(plan_and_check((instance, spec, seed))[0])
    iterations = np.array([it for _, _, it in log], dtype=int)
    return {
        "instances": len(instances), "trajectories": kept, "solves": len(log),
        "by_status": dict(Counter(f"{status}, {POLISH.get(p, f'polish {p}')}" for status, p, _ in log).most_common()),
        "median_iterations": float(np.median(iterations)) if len(log) else 0.0,
        "at_max_iter": int((iterations >= spec.qp.max_iter).sum()),
    }  # fmt: skip


def compare(a: dict[int, np.ndarray], b: dict[int, np.ndarray]) -> dict:
    """Per trajectory id, max |Δ position| (m) between two crate outputs ``{traj_id: (T, 3)}``: how many differ by
    more than each of :data:`THRESHOLDS_M`, the median and the largest difference."""
    if a.keys() != b.keys():
        only = sorted(a.keys() ^ b.keys())
        raise ArtifactError(f"the two crate outputs hold different trajectories ({len(only)} ids in one only, e.g. "
                            f"{only[:5]}); compare outputs of the same params")  # fmt: skip
    shapes = [k for k in a if a[k].shape != b[k].shape]
    if shapes:
        raise ArtifactError(f"trajectories {shapes[:5]} have different lengths in the two outputs: compare outputs "
                            "of the same params")  # fmt: skip
    diff = np.array([float(np.abs(a[k] - b[k]).max()) if a[k].size else 0.0 for k in sorted(a)])
    return {"trajectories": len(diff), "max_m": float(diff.max()) if len(diff) else 0.0,
            "median_m": float(np.median(diff)) if len(diff) else 0.0,
            "differing_by_more_than": {f"{t:g}": int((diff > t).sum()) for t in THRESHOLDS_M}}  # fmt: skip


def status_lines(r: dict) -> list[str]:
    lines = [f"crate QPs: {r['solves']} axis solves over {r['instances']} instances, {r['trajectories']} trajectories "
             f"kept; median {r['median_iterations']:.0f} ADMM iterations, {r['at_max_iter']} at max_iter"]  # fmt: skip
    lines += [f"  {n:6d} ({100 * n / max(r['solves'], 1):5.1f} %)  {key}" for key, n in r["by_status"].items()]
    return lines


def compare_lines(r: dict) -> list[str]:
    over = ", ".join(f"> {t} m: {n}" for t, n in r["differing_by_more_than"].items())
    return [f"crate outputs compared: {r['trajectories']} trajectories; max |Δ position| {r['max_m']:.3g} m, "
            f"median {r['median_m']:.3g} m; trajectories differing {over}"]  # fmt: skip
