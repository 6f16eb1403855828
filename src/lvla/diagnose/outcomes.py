"""What the closed-loop rollouts did, per rollout and by task family, beside the demonstrations.

Per rollout: NL task success (the eval's ``ordered_visits``), how many targets were visited in order,
whether and when the first target was reached, the closest approach to it (distance, step), the first
collision (step, what was hit, the stage it ended), the flown speed and the commanded speed (over the whole episode,
per 10-step bin, and after the longest demonstration of its task has ended). By family the rates and
their distributions, and the demonstrations' own commanded speed per bin and first-visit step.
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from lvla.diagnose.geometry import box_distance
from lvla.diagnose.inputs import Demo
from lvla.diagnose.summary import pct, stats
from lvla.evaluate.metrics import visit_steps
from lvla.scenes.tasks import FAMILIES
from lvla.sim.episode import held

BIN = 10  # steps per speed bin


def speed_bins(positions: np.ndarray, rate_hz: float) -> np.ndarray:
    """Mean speed (m/s) of the steps of ``positions`` (T, 3) per :data:`BIN`-step bin."""
    speed = np.linalg.norm(np.diff(positions, axis=0), axis=1) * rate_hz
    return np.array([speed[a : a + BIN].mean() for a in range(0, len(speed), BIN)])


def demo_reference(demos: dict[int, Demo], episode_steps: int, rate_hz: float) -> dict:
    """The demonstrations as the rollouts are judged against them: the longest demonstration per (warehouse, task)
    in samples, and per family the commanded speed per bin (held to the episode) and the first-visit step."""
    longest: dict[tuple[int, int], int] = {}
    bins: dict[str, list[np.ndarray]] = {}
    first: dict[str, list[int]] = {}
    speed: dict[str, list[float]] = {"all": []}
    for d in demos.values():
        key, episode = (d.env_id, d.task_id), held(d.position, episode_steps + 1)
        longest[key] = max(longest.get(key, 0), len(d.position))
        bins.setdefault(d.family, []).append(speed_bins(episode, rate_hz))
        first.setdefault(d.family, []).extend(visit_steps(d.position, d.targets)[:1])
        mean = float(np.linalg.norm(np.diff(episode, axis=0), axis=1).mean() * rate_hz)
        speed.setdefault(d.family, []).append(mean)
        speed["all"].append(mean)
    return {
        "longest": longest,
        "speed_bins": {f: np.mean(v, axis=0).round(3).tolist() for f, v in bins.items()},
        "first_visit_step": {f: stats(v, 1) for f, v in first.items()},
        "mean_cmd_speed": {f: stats(v, 3) for f, v in speed.items()},
    }


def analyse(rec: dict, longest: int, rate_hz: float) -> dict:
    """The metrics of one raw rollout record (:func:`lvla.diagnose.closedloop.rollouts`); ``longest``: samples of
    the longest demonstration of its task."""
    traj, targets, flags = rec["trajectory"], rec["targets"], rec["collisions"]
    visits = visit_steps(traj, targets)
    d_first = box_distance(traj, targets[0])
    first = int(np.argmax(flags)) if flags.any() else -1
    cmd_speed = np.linalg.norm(np.diff(rec["commands"], axis=0), axis=1) * rate_hz
    after = cmd_speed[longest - 1 :]
    return {
        "env_id": rec["env_id"],
        "entry_id": rec["entry_id"],
        "start": rec["start"],
        "split": rec["split"],
        "task_id": rec["task_id"],
        "family": rec["family"],
        "n_targets": len(targets),
        "nl_task": len(visits) == len(targets),
        "stl_sat": rec["rho"] >= 0.0,
        "stages_done": len(visits),
        "visit_steps": visits,
        "first_target_reached": bool((d_first == 0).any()),
        "first_target_min_dist": float(d_first.min()),
        "first_target_min_step": int(d_first.argmin()),
        "collision": first >= 0,
        "first_collision": first,
        "first_hit": list(rec["touched"][first]) if first >= 0 else [],
        "stage_at_collision": int(sum(v <= first for v in visits)) if first >= 0 else -1,
        "z_at_collision": float(traj[first + 1, 2]) if first >= 0 else float("nan"),
        "mean_speed": float(np.linalg.norm(np.diff(traj, axis=0), axis=1).mean() * rate_hz),
        "mean_cmd_speed": float(cmd_speed.mean()),
        "cmd_speed_bins": speed_bins(rec["commands"], rate_hz).tolist(),
        "cmd_speed_after_demo_end": float(after.mean()) if len(after) else float("nan"),
        "demo_longest": longest,
    }


def block(rows: list[dict]) -> dict:
    """Rates (percent) and distributions over ``rows`` (one family, or all)."""
    if not rows:
        return {"rollouts": 0}
    k = max(r["n_targets"] for r in rows)
    hit = [r for r in rows if r["collision"]]
    out = {
        "rollouts": len(rows),
        "nl_task": pct(r["nl_task"] for r in rows),
        "stl_sat": pct(r["stl_sat"] for r in rows),
        "first_target_reach": pct(r["first_target_reached"] for r in rows),
        "collision": pct(r["collision"] for r in rows),
        **{f"stage_{j + 1}": pct(r["stages_done"] > j for r in rows if r["n_targets"] > j) for j in range(k)},
        **{
            f"stage_{j + 1}_given_{j}": pct(
                r["stages_done"] > j for r in rows if r["n_targets"] > j and r["stages_done"] >= j
            )
            for j in range(1, k)
        },
        "first_target_min_dist_m": stats((r["first_target_min_dist"] for r in rows), 3),
        "first_target_min_step": stats((r["first_target_min_step"] for r in rows), 1),
        "first_visit_step": stats((r["visit_steps"][0] for r in rows if r["visit_steps"]), 1),
        "first_collision_step": stats((r["first_collision"] for r in hit), 1),
        "first_collision_with": dict(Counter(kind for r in hit for kind in r["first_hit"])),
        "collision_before_first_visit": pct(r["stage_at_collision"] == 0 for r in hit),
        "collision_after_demo_end": pct(r["first_collision"] + 1 >= r["demo_longest"] for r in hit),
        "z_at_collision_m": stats((r["z_at_collision"] for r in hit), 3),
        "mean_speed_mps": stats((r["mean_speed"] for r in rows), 3),
        "mean_cmd_speed_mps": stats((r["mean_cmd_speed"] for r in rows), 3),
        "cmd_speed_after_demo_end_mps": stats((r["cmd_speed_after_demo_end"] for r in rows), 3),
        "cmd_speed_bins_mps": np.mean([r["cmd_speed_bins"] for r in rows], axis=0).round(3).tolist(),
    }
    return out


def by_family(rows: list[dict], reference: dict | None = None) -> dict:
    """``all``, one block per task family present (with the demonstrations' speed bins and first-visit step)
    and one per evaluation split (``split_<name>``: the Seen split's is the one to choose settings on)."""
    out = {"all": block(rows)}
    for family in FAMILIES:
        part = [r for r in rows if r["family"] == family]
        if part:
            out[family] = block(part)
    for split in sorted({r["split"] for r in rows}):
        out[f"split_{split}"] = block([r for r in rows if r["split"] == split])
    for family, b in out.items():
        if reference is not None and family in reference["mean_cmd_speed"]:
            b["demo_mean_cmd_speed_mps"] = reference["mean_cmd_speed"][family]
            if family in reference["speed_bins"]:
                b["demo_speed_bins_mps"] = reference["speed_bins"][family]
                b["demo_first_visit_step"] = reference["first_visit_step"][family]
    return out


def outcomes(records: list[dict], reference: dict, rate_hz: float) -> tuple[list[dict], dict]:
    """(per-rollout rows, their summary by family) of raw closed-loop records."""
    rows = [analyse(r, reference["longest"].get((r["env_id"], r["task_id"]), 1), rate_hz) for r in records]
    return rows, by_family(rows, reference)
