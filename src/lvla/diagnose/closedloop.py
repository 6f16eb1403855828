"""Closed loop: the eval's rollouts (``lvla.evaluate.rollout.rollout_warehouse``) step for step, instrumented.

The loop is the eval's own (:func:`lvla.evaluate.rollout.fly`) on a tracing simulator: with the default
:class:`~lvla.diagnose.settings.Variant` and all entries its trajectories are bit-identical to
``eval@<method>``'s. It also keeps the commanded positions,
the collision flags and what was hit at every step, and the chunk of every query.
"""

from __future__ import annotations

import numpy as np
import torch

from lvla.diagnose.inputs import Inputs
from lvla.diagnose.settings import DiagnoseConfig, Variant
from lvla.diagnose.summary import progress
from lvla.diagnose.tracing import TracingSimulator
from lvla.evaluate.metrics import ordered_visits
from lvla.evaluate.rollout import Entry, EvalConfig, flatten_entries, fly
from lvla.scenes.model import Warehouse
from lvla.stl.robustness import robustness


def rollouts(policy, processor, xml: str, warehouse: Warehouse, entries: list[Entry], s: EvalConfig) -> list[dict]:
    """One raw record per (entry, start) of one warehouse: ids, targets, formula, trajectory (H+1, 3), commands
    (H+1, 3), collision flags (H,), the geom kinds hit per step, the query steps and their chunks (Q, K, 3)."""
    sim = TracingSimulator(xml, s.sim, resolution=s.resolution)
    with torch.no_grad():
        queries = fly(policy, processor, sim, warehouse, entries, s)
    trajectories, commands = sim.trajectory(), sim.command_array()
    sim.close()
    steps = np.asarray([q for q, _ in queries])
    return [
        {
            "entry_id": e.entry_id,
            "split": e.split,
            "start": i,
            "task_id": e.task_id,
            "targets": e.targets,
            "formula": e.formula,
            "trajectory": trajectories[b],
            "commands": commands[b],
            "collisions": np.asarray(sim.collisions[b], dtype=bool),
            "touched": sim.touched[b],
            "query_steps": steps,
            "chunks": np.stack([c[b] for _, c in queries]),
        }
        for b, (e, i) in enumerate(flatten_entries(entries))
    ]


def _rho(record: dict, signals: tuple[str, ...]) -> float:
    """ρ of the entry's own formula on the rollout (the exact monitor, as ``eval@<method>`` scores it)."""
    return float(robustness([record["formula"]], record["trajectory"][None], signals)[0, 0])


def closed_loop(
    policy,
    processor,
    inputs: Inputs,
    per_env: dict[int, list[Entry]],
    cfg: DiagnoseConfig,
    variant: Variant | None = None,
) -> list[dict]:
    """Every rollout of ``per_env``'s entries under ``variant``, warehouse by warehouse, each record with its
    ``env_id``, task ``family`` and ``rho`` of its own formula (default variant: the eval itself)."""
    variant = variant or Variant()
    s = variant.settings(cfg.eval, policy.cfg.chunk)
    out = []
    for env in progress(sorted(per_env), f"closed loop {variant.name}", len(per_env)):
        records = rollouts(policy, processor, inputs.mjcf[env], inputs.scenes.warehouses[env], per_env[env], s)
        out += [
            r | {"env_id": env, "family": inputs.family(env, r["task_id"]), "rho": _rho(r, cfg.signals)}
            for r in records
        ]
    return out


def eval_match(records: list[dict], rollouts_table) -> dict:
    """How far ``records`` are from the rollouts ``eval@<method>`` wrote (a table of ROLLOUTS_SCHEMA): the largest
    |Δ position| over the rollouts both have, and how many NL-task or collision outcomes differ."""
    rows = {(r["entry_id"], r["start"]): r for r in rollouts_table.to_pylist()}
    shared = [(r, rows[(r["entry_id"], r["start"])]) for r in records if (r["entry_id"], r["start"]) in rows]
    if not shared:
        return {"rollouts": 0}
    delta = max(float(np.abs(r["trajectory"] - np.asarray(e["trajectory"])).max()) for r, e in shared)
    differ = sum(
        ordered_visits(r["trajectory"], r["targets"]) != e["nl_task"] or bool(r["collisions"].any()) != e["collision"]
        for r, e in shared
    )
    return {"rollouts": len(shared), "max_abs_trajectory_difference_m": delta, "outcomes_differing": differ}
