"""Harness sanity: every demonstration's own commands executed through the closed-loop simulator.

A demonstration's samples are the controller's commands. Its next ``actions_per_query`` samples are
executed per query, as a policy's chunk would be, its final rest state held to the episode's length,
by the eval's simulator from the demonstration's own start; the result is scored with the eval's
``ordered_visits`` and collision flags. A sound harness scores ~100 % task success and ~0 %
collisions; what it does not is a defect of the harness, not of a policy.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import replace

import numpy as np

from lvla.diagnose.geometry import visit_depths
from lvla.diagnose.inputs import Demo, Inputs
from lvla.diagnose.settings import DiagnoseConfig
from lvla.diagnose.summary import pct, progress, stats
from lvla.diagnose.tracing import TracingSimulator
from lvla.evaluate.metrics import ordered_visits
from lvla.evaluate.rollout import EvalConfig
from lvla.seeds import derive_seed
from lvla.sim.episode import held


def replay(xml: str, demos: list[Demo], s: EvalConfig, seeds: list[int]) -> list[dict]:
    """One record per demonstration of one warehouse: its commands flown for ``s.episode_steps`` steps."""
    sim = TracingSimulator(xml, s.sim)
    sim.reset(np.stack([d.position[0] for d in demos]), seeds)
    episodes = [held(d.position, s.episode_steps + 1) for d in demos]
    done = 0
    while done < s.episode_steps:
        n = min(s.actions_per_query, s.episode_steps - done)
        sim.execute(np.stack([e[done + 1 : done + 1 + n] for e in episodes]))
        done += n
    trajectories = sim.trajectory()
    sim.close()
    records = []
    for b, (d, episode) in enumerate(zip(demos, episodes, strict=True)):
        flags = np.asarray(sim.collisions[b], dtype=bool)
        first = int(np.argmax(flags)) if flags.any() else -1
        records.append(
            {
                "traj_id": d.traj_id,
                "env_id": d.env_id,
                "task_id": d.task_id,
                "family": d.family,
                "nl_task": ordered_visits(trajectories[b], d.targets),
                "collision": bool(flags.any()),
                "first_collision": first,
                "hit": list(sim.touched[b][first]) if first >= 0 else [],
                "demo_nl_task": ordered_visits(episode, d.targets),
                "max_tracking_error": float(np.abs(trajectories[b] - episode).max()),
                "visit_depths": visit_depths(episode, d.targets),
            }
        )
    return records


def summarize(records: list[dict]) -> dict:
    """Task success and collisions of the replays, the demonstrations' own success (no simulator), tracking
    error, visit depths, and the failures (the first 20, and their count per task family)."""
    failed = [r for r in records if not r["nl_task"] or r["collision"]]
    depths = [x for r in records for x in r["visit_depths"]]
    return {
        "demonstrations": len(records),
        "nl_task": pct(r["nl_task"] for r in records),
        "collision": pct(r["collision"] for r in records),
        "demo_itself_nl_task": pct(r["demo_nl_task"] for r in records),
        "collided_with": dict(Counter(k for r in records for k in r["hit"])),
        "first_collision_step": stats((r["first_collision"] for r in records if r["collision"]), 1),
        "max_tracking_error_m": stats(r["max_tracking_error"] for r in records),
        "demo_visit_depth_m": stats(depths),
        "demo_visits_shallower_than_2cm": pct(np.asarray(depths) < 0.02),
        "failed_by_family": dict(Counter(r["family"] for r in failed)),
        "failed": [{k: r[k] for k in ("traj_id", "env_id", "task_id", "nl_task", "hit")} for r in failed[:20]],
    }


def harness(inputs: Inputs, cfg: DiagnoseConfig, sigmas: tuple[float, ...] | None = None) -> dict:
    """Every demonstration replayed at each disturbance of ``sigmas`` (default: the params' σ_w, and 0)."""
    sigmas = (cfg.eval.sim.sigma_w, 0.0) if sigmas is None else sigmas
    per_env: dict[int, list[Demo]] = {}
    for d in sorted(inputs.demos.values(), key=lambda d: d.traj_id):
        per_env.setdefault(d.env_id, []).append(d)
    out = {}
    for sigma in dict.fromkeys(sigmas):
        s = replace(cfg.eval, sim=replace(cfg.eval.sim, sigma_w=float(sigma)))
        records = []
        for env, demos in progress(sorted(per_env.items()), f"harness sigma_w={sigma:g}", len(per_env)):
            seeds = [derive_seed(cfg.seed, "diagnose", "harness", d.traj_id) for d in demos]
            records += replay(inputs.mjcf[env], demos, s, seeds)
        out[f"sigma_w={sigma:g}"] = summarize(records)
    return out
