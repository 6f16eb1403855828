"""`lvla bench crate`: QP factorization reuse, and the whole CRATE stage at the paper's scale.

The reuse ratio is reported, not targeted: the paper's claim that reusing the KKT factorization pays is
OSQP's (its set-up scales and factorizes a sparse KKT system). The exact dense solver's set-up of a 20-40
variable QP costs little beside its active-set iterations, so reuse buys about 1.1-1.25x (measured).
"""

from __future__ import annotations

import time
from collections import Counter
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from lvla.crate.generate import generate
from lvla.crate.plan import CrateConfig, Instance, _attractors, _corridors, inner_boxes
from lvla.crate.qp import CorridorQP
from lvla.crate.timing import allocate

TARGET_SCALE_S = 180.0


@dataclass(frozen=True)
class ReuseResult:
    solves: int
    reuse_per_s: float
    fresh_per_s: float
    solved_reuse: int
    solved_fresh: int

    @property
    def ratio(self) -> float:
        return self.reuse_per_s / self.fresh_per_s


def _groups(instances: Sequence[Instance], spec: CrateConfig, draws: int, rng: np.random.Generator) -> list:
    """Per corridor: its QP inputs at one timing and ``draws`` (start, attractors) draws."""
    groups = []
    for instance in instances:
        inner = inner_boxes(instance, spec)
        for corridor in _corridors(instance, spec, Counter()):
            durations = allocate(
                corridor.lengths, corridor.leg_ends, rng.uniform(*spec.duration_range), spec.rate_hz, spec.t_max
            )
            reach = dict(zip(corridor.leg_ends, inner, strict=True))
            picks = [(rng.uniform(*instance.start), _attractors(corridor.boxes, spec.sigma, rng)) for _ in range(draws)]
            groups.append((corridor.boxes, reach, durations, picks))
    return groups


def bench_reuse(instances: Sequence[Instance], spec: CrateConfig, draws: int = 30, seed: int = 0) -> ReuseResult:
    """Solves per second (3 axes per draw) with one factorization per timing vs one per solve, same draws."""
    return _timed_reuse(_groups(instances, spec, draws, np.random.default_rng(seed)), spec)


def _timed_reuse(groups: list, spec: CrateConfig) -> ReuseResult:
    for boxes, reach, durations, picks in groups[:1]:  # warm-up: the first path timed must not pay for first calls
        qp = CorridorQP(boxes, reach, durations, spec.qp)
        for s, a in picks:
            qp.solve(s, a)
            qp.solve_fresh(s, a)
    start = time.perf_counter()
    reuse = []
    for boxes, reach, durations, picks in groups:
        qp = CorridorQP(boxes, reach, durations, spec.qp)  # the one set-up of this timing, timed
        reuse += [qp.solve(s, a)[1] for s, a in picks]
    t_reuse = time.perf_counter() - start
    start = time.perf_counter()
    fresh = []
    for boxes, reach, durations, picks in groups:
        qp = CorridorQP(boxes, reach, durations, spec.qp)
        fresh += [qp.solve_fresh(s, a)[1] for s, a in picks]
    t_fresh = time.perf_counter() - start
    n = 3 * len(reuse)
    return ReuseResult(n, n / t_reuse, n / t_fresh, reuse.count("solved"), fresh.count("solved"))


def bench_scale(instances: Sequence[Instance], spec: CrateConfig, seed: int, **fan_out: Any) -> tuple[float, int, dict]:
    """Wall time of the crate stage's work (fan-out included) at the given scale."""
    start = time.perf_counter()
    trajectories, per_task = generate(instances, spec, seed, **fan_out)
    seconds = time.perf_counter() - start
    totals = Counter()
    for row in per_task:
        totals.update({k: v for k, v in row.items() if k not in ("env_id", "task_id")})
    return seconds, len(trajectories), dict(totals)


def report_reuse(r: ReuseResult, draws: int) -> str:
    return "\n".join(
        [
            f"crate QP bench: {r.solves} per-axis QP solves ({draws} draws per route timing, 3 axes each)",
            f"  one factorization per timing : {r.reuse_per_s:9,.0f} solves/s ({r.solved_reuse} draws solved)",
            f"  factorized again per solve   : {r.fresh_per_s:9,.0f} solves/s ({r.solved_fresh} draws solved)",
            f"  ratio                        : {r.ratio:9.2f}x",
        ]
    )


def report_scale(seconds: float, n_traj: int, n_instances: int, totals: dict, workers: int) -> str:
    verdict = "met" if seconds <= TARGET_SCALE_S else "MISSED"
    return "\n".join(
        [
            f"crate stage at the paper's scale: {n_instances} instances, {workers} workers",
            f"  wall time     : {seconds:7.1f} s  (target <= {TARGET_SCALE_S:.0f} s: {verdict})",
            f"  trajectories  : {n_traj} ({totals.get('qp_draws', 0)} QP draws, {totals.get('qp_infeasible', 0)} "
            f"infeasible, {totals.get('qp_inaccurate', 0)} inaccurate, {totals.get('routes_found', 0)} routes)",
        ]
    )
