"""Grounding probes at τ = 0: which parts of the observation decide the chunk?

On τ = 0 demonstration frames, with the same flow noise, the chunk is sampled again with one part replaced:

* ``swap_images``: both cameras' frames of a demonstration of the same task family in another warehouse;
* ``swap_scene``: the asset tokens of that other warehouse (policies with scene tokens only);
* ``swap_instruction``: the instruction of another task of the same warehouse;
* ``reach_two_reverse_two``: reach_two's instruction for reverse_two and back (the same two regions in the
  other order: only the order of the words tells them apart);
* ``swap_formula``: another frame's formula φ (STL-aware policies only), everything else the same;

and the mean |Δ chunk| at k = 39 is set against ``resample_noise``, the spread of drawing the noise again
(what the observation does not decide). A part the policy ignores moves the chunk by exactly 0.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from lvla.diagnose.geometry import box_distance
from lvla.diagnose.inputs import Demo
from lvla.diagnose.openloop import chunk_indices
from lvla.diagnose.sampling import sample_chunks
from lvla.diagnose.summary import pct, stats
from lvla.scenes.tables import Scenes
from lvla.seeds import derive_seed
from lvla.train.data import Demonstrations

PARTNER = {"reach_two": "reverse_two", "reverse_two": "reach_two"}


def tau0_keys(demos: Demonstrations, meta: dict[int, Demo], per_task: int, seed: int) -> np.ndarray:
    """(N, 2) τ = 0 frames: up to ``per_task`` demonstrations of every (warehouse, task), seeded."""
    rng = np.random.default_rng(derive_seed(seed, "diagnose", "probe_frames"))
    per: dict[tuple[int, int], list[int]] = {}
    for t in sorted(meta):
        if (t, 0) in demos.frame_index:
            per.setdefault((meta[t].env_id, meta[t].task_id), []).append(t)
    picked = sorted(int(t) for k in sorted(per) for t in rng.permutation(per[k])[:per_task])
    return np.array([[t, 0] for t in picked], dtype=np.int64).reshape(-1, 2)


def _family_task(scenes: Scenes, env_id: int, family: str) -> int | None:
    return next((t.task_id for (e, _), t in sorted(scenes.tasks.items()) if e == env_id and t.family == family), None)


def _shift(pred: np.ndarray, base: np.ndarray, k: int, noise: float | None) -> dict:
    delta = np.linalg.norm(pred - base, axis=-1)[:, k]
    out = {f"delta_k{k}_m": stats(delta, 4), "frames": int(len(delta))}
    if noise:
        out["relative_to_noise"] = round(float(delta.mean()) / noise, 3)
    return out


def _nearer(pred: np.ndarray, base: np.ndarray, firsts: list[np.ndarray | None], k: int) -> float | None:
    """% of frames whose swapped chunk ends nearer the new task's first target than the original chunk does."""
    pairs = [(p, b, box) for p, b, box in zip(pred[:, k], base[:, k], firsts, strict=True) if box is not None]
    return pct(box_distance(p, box) < box_distance(b, box) for p, b, box in pairs)


def probe(
    policy,
    processor,
    demos: Demonstrations,
    meta: dict[int, Demo],
    scenes: Scenes,
    keys: np.ndarray,
    formulas: Sequence[str] | None,
    seed: int,
) -> dict:
    """Mean |Δ chunk| at the last reported k for each intervention of the module docstring, and the noise spread."""
    rng = np.random.default_rng(derive_seed(seed, "diagnose", "probe"))
    info = [meta[int(t)] for t in keys[:, 0]]
    k = chunk_indices(policy.cfg.chunk)[-1]

    def run(
        subset: np.ndarray | None = None, draw: int = 0, given: Sequence[str] | None = None, **overrides
    ) -> np.ndarray:
        idx = np.arange(len(keys)) if subset is None else subset
        f = [(given or formulas)[i] for i in idx] if formulas else None
        return sample_chunks(policy, processor, demos, keys[idx], f, seed, draw, **overrides)

    base, again = run(), run(draw=1)
    noise = float(np.linalg.norm(again - base, axis=-1)[:, k].mean()) if len(keys) else None
    out: dict = {"frames": int(len(keys)), "k": k, "resample_noise": _shift(again, base, k, None)}
    # another warehouse's τ = 0 frame of the same task family (the same warehouse when there is no other)
    pool: dict[str, list[Demo]] = {}
    for t in sorted(meta):
        if (t, 0) in demos.frame_index:
            pool.setdefault(meta[t].family, []).append(meta[t])
    others = []
    for d in info:
        away = [o for o in pool[d.family] if o.env_id != d.env_id] or pool[d.family]
        others.append(away[int(rng.integers(len(away)))])
    rows = np.array([demos.frame_index[(o.traj_id, 0)] for o in others], dtype=np.int64)
    out["swap_images"] = _shift(run(ego_rows=rows, room_rows=rows), base, k, noise)
    out["swap_images"]["other_warehouse"] = pct(o.env_id != d.env_id for o, d in zip(others, info, strict=True))
    if getattr(policy.cfg, "scene_input", "none") != "none":
        swapped = [scenes.warehouses[o.env_id] for o in others]
        out["swap_scene"] = _shift(run(warehouses=swapped), base, k, noise)
    else:
        out["swap_scene"] = {"applicable": False}
    # another task of the same warehouse
    tasks = [[t for (e, t) in sorted(scenes.tasks) if e == d.env_id and t != d.task_id] for d in info]
    new = [int(ts[int(rng.integers(len(ts)))]) if ts else d.task_id for ts, d in zip(tasks, info, strict=True)]
    pred = run(instructions=[scenes.task(d.env_id, t).instruction for d, t in zip(info, new, strict=True)])
    out["swap_instruction"] = _shift(pred, base, k, noise)
    out["swap_instruction"]["ends_nearer_new_first_target"] = _nearer(pred, base, _firsts(scenes, info, new), k)
    pick = np.array(
        [
            i
            for i, d in enumerate(info)
            if d.family in PARTNER and _family_task(scenes, d.env_id, PARTNER[d.family]) is not None
        ],
        dtype=np.int64,
    )
    if len(pick):
        sub = [info[i] for i in pick]
        partner = [_family_task(scenes, d.env_id, PARTNER[d.family]) for d in sub]
        pred = run(pick, instructions=[scenes.task(d.env_id, t).instruction for d, t in zip(sub, partner, strict=True)])
        noise_sub = float(np.linalg.norm(again[pick] - base[pick], axis=-1)[:, k].mean())
        out["reach_two_reverse_two"] = _shift(pred, base[pick], k, noise_sub) | {
            "ends_nearer_new_first_target": _nearer(pred, base[pick], _firsts(scenes, sub, partner), k)
        }
    out["swap_formula"] = _swap_formula(run, base, formulas, k, noise, rng)
    return out


def _swap_formula(
    run, base: np.ndarray, formulas: Sequence[str] | None, k: int, noise: float | None, rng: np.random.Generator
) -> dict:
    """Each frame given another frame's φ (one that differs from its own): does the chunk read the formula?"""
    distinct = sorted(set(formulas or ()))
    if len(distinct) < 2:
        return {"applicable": False}
    given = []
    for f in formulas:
        others = [g for g in distinct if g != f]
        given.append(others[int(rng.integers(len(others)))])
    return _shift(run(given=given), base, k, noise)


def _firsts(scenes: Scenes, info: list[Demo], tasks: list[int]) -> list[np.ndarray | None]:
    """The new task's first target box where it differs from the frame's own task's, else None."""
    out = []
    for d, t in zip(info, tasks, strict=True):
        w, first = scenes.warehouses[d.env_id], scenes.task(d.env_id, t).target_ids[0]
        box = np.array([w.targets[first].lo, w.targets[first].hi], dtype=float)
        out.append(None if np.allclose(box, d.targets[0]) else box)
    return out
