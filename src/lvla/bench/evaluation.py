"""`lvla bench eval`: where one warehouse's closed-loop evaluation spends its time.

It flies the warehouse's evaluation entries exactly as a job of ``eval@<method>`` does (one torch thread, the
batch of all its rollouts, :func:`lvla.evaluate.rollout.fly`), with timers around the three things a query round
does: render both cameras of every rollout (``BatchSimulator.observe``), assemble the policy's batch
(``Processor.observations``: tokens, formula graphs, scene tokens) and sample the chunks
(``Policy.sample_actions``: the prefix once, the expert at every Euler step), then execute the actions in the
simulator (``BatchSimulator.execute``).
"""

from __future__ import annotations

import time
from collections import defaultdict
from collections.abc import Callable

import torch

from lvla.evaluate.rollout import Entry, EvalConfig, fly
from lvla.models.policy import Policy
from lvla.models.processor import Processor
from lvla.scenes.model import Warehouse
from lvla.sim.simulator import BatchSimulator

PARTS = ("render", "batch", "inference", "simulate")


def _timed(owner: object, attr: str, into: dict[str, float], part: str) -> None:
    inner: Callable = getattr(owner, attr)

    def timed(*args, **kwargs):
        start = time.perf_counter()
        try:
            return inner(*args, **kwargs)
        finally:
            into[part] += time.perf_counter() - start

    setattr(owner, attr, timed)  # an instance attribute: the class and every other instance are untouched


def bench_eval(
    policy: Policy, processor: Processor, xml: str, warehouse: Warehouse, entries: list[Entry], s: EvalConfig
) -> dict[str, float]:
    """Seconds spent per part over one warehouse's rollouts, the total, and the counts to divide by."""
    seconds: dict[str, float] = defaultdict(float)
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # as eval's jobs
    sim = BatchSimulator(xml, s.sim, resolution=s.resolution)
    _timed(sim, "observe", seconds, "render")
    _timed(sim, "execute", seconds, "simulate")
    _timed(processor, "observations", seconds, "batch")
    _timed(policy, "sample_actions", seconds, "inference")
    try:
        start = time.perf_counter()
        with torch.no_grad():
            queries = fly(policy, processor, sim, warehouse, entries, s)
        total = time.perf_counter() - start
    finally:
        sim.close()
        for owner, attr in ((processor, "observations"), (policy, "sample_actions")):
            delattr(owner, attr)
        torch.set_num_threads(threads)
    rollouts = sum(len(e.starts) for e in entries)
    return {**{p: seconds[p] for p in PARTS}, "total": total, "rollouts": rollouts, "queries": len(queries)}


def report(method: str, r: dict[str, float], per_method_rollouts: int, swapped: bool) -> str:
    rollouts, queries, total = int(r["rollouts"]), int(r["queries"]), r["total"]
    flights = 2 if swapped else 1
    lines = [
        f"eval bench, {method}: one warehouse, {rollouts} rollouts in one batch, {queries} query rounds, "
        f"{total:.1f} s ({total / rollouts:.2f} s per rollout)",
        f"  {'part':42s} {'s':>7s} {'share':>6s} {'ms/round':>9s}",
    ]
    what = {
        "render": "render both cameras (observe)",
        "batch": "assemble the batch (Processor)",
        "inference": "sample the chunks (prefix + Euler steps)",
        "simulate": "execute the actions (simulator)",
    }
    for part in PARTS:
        lines.append(f"  {what[part]:42s} {r[part]:7.2f} {r[part] / total:6.1%} {r[part] / queries * 1e3:9.1f}")
    rest = total - sum(r[p] for p in PARTS)
    lines.append(f"  {'the rest (noise, bookkeeping)':42s} {rest:7.2f} {rest / total:6.1%}")
    lines.append(
        f"  a whole eval@{method}: {per_method_rollouts} rollouts x {flights} "
        f"({'own and swapped formula' if swapped else 'STL-blind: flown once'}) ≈ "
        f"{total / rollouts * per_method_rollouts * flights:.0f} s of one core"
    )
    return "\n".join(lines)
