"""Open loop: the policy's chunks on rendered demonstration frames against the demonstration's own chunk.

Frames fall in three phases: τ = 0 (the first query of a rollout), the flight (0 < τ < the demonstration's
last sample) and the hover (the demonstration holds its final rest state; frames exist there since the
render stage covers the whole episode). Per phase:

* the chunk error |â_k − a_k| at k = 0 / 9 / 39, and holding still as the baseline (|a_k − p_τ|);
* the time-free path error: the distance of â_k to the demonstration's own path, and to the nearest path of
  any demonstration of the task (each shifted to this demonstration's start): a sampler that picks any
  demonstrated route at any speed scores ~0 on the second;
* in windows where the demonstration's chunk enters the next target box, whether the sampled chunk does too,
  and how close it comes;
* the spread of the chunk at k = 39 from resampling the noise alone (what the frame does not decide).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from lvla.diagnose.geometry import box_distance, nearest_path_distance, path_distance
from lvla.diagnose.inputs import Demo
from lvla.diagnose.sampling import sample_chunks
from lvla.diagnose.summary import pct, stats
from lvla.evaluate.metrics import visit_steps
from lvla.seeds import derive_seed
from lvla.train.data import Demonstrations

KS = (0, 9, 39)
PHASES = ("tau0", "flight", "hover")


def chunk_indices(chunk: int) -> tuple[int, ...]:
    """The chunk indices reported (k = 0 / 9 / 39, clipped to a shorter chunk)."""
    return tuple(sorted({min(k, chunk - 1) for k in KS}))


def phase_of(step: int, n_samples: int) -> str:
    """tau0 | flight | hover of a frame at ``step`` of an ``n_samples`` demonstration."""
    return "tau0" if step == 0 else "flight" if step < n_samples - 1 else "hover"


def pick_frames(keys: np.ndarray, lengths: dict[int, int], n: int | None, seed: int) -> np.ndarray:
    """Up to ``n`` frames (all for None) of (trajectory, step) ``keys``, a third per phase (the rest of a phase that
    has fewer goes to the others), drawn with a seeded generator; sorted."""
    keys = np.asarray(keys, dtype=np.int64).reshape(-1, 2)
    if n is None or n >= len(keys):
        return keys[np.lexsort((keys[:, 1], keys[:, 0]))]
    rng = np.random.default_rng(derive_seed(seed, "diagnose", "openloop_frames"))
    phases = np.array([phase_of(int(s), lengths[int(t)]) for t, s in keys])
    pools = {p: rng.permutation(np.flatnonzero(phases == p)) for p in PHASES}
    take, left = dict.fromkeys(PHASES, 0), n
    while left > 0:  # n < len(keys): some phase always has frames left
        open_ = [p for p in PHASES if take[p] < len(pools[p])]
        share = max(left // len(open_), 1)
        for p in open_:
            grow = min(share, len(pools[p]) - take[p], left)
            take[p], left = take[p] + grow, left - grow
    picked = keys[np.concatenate([pools[p][: take[p]] for p in PHASES])]
    return picked[np.lexsort((picked[:, 1], picked[:, 0]))]


def task_routes(meta: dict[int, Demo]) -> dict[tuple[int, int], list[np.ndarray]]:
    """Every demonstration's path as an offset from its own start, by (warehouse, task)."""
    routes: dict[tuple[int, int], list[np.ndarray]] = {}
    for d in meta.values():
        routes.setdefault((d.env_id, d.task_id), []).append(d.position - d.position[0])
    return routes


def frame_errors(pred: np.ndarray, keys: np.ndarray, demos: Demonstrations, meta: dict[int, Demo]) -> dict:
    """Per-frame errors of chunks ``pred`` (N, K, 3): arrays keyed err, hold, path_own, path_task (at the reported
    k), demo_enters, pred_enters, pred_min_dist (the next target), phase."""
    ks = list(chunk_indices(pred.shape[1]))
    routes = task_routes(meta)
    out: dict[str, list] = {
        k: [] for k in ("err", "hold", "path_own", "path_task", "demo_enters", "pred_enters", "pred_min_dist", "phase")
    }
    visits = {t: visit_steps(d.position, d.targets) for t, d in meta.items()}
    for p, (t, s) in zip(pred, keys, strict=True):
        d, t, s = meta[int(t)], int(t), int(s)
        true, origin = demos.chunk_at(t, s), demos.position_at(t, s)
        out["err"].append(np.linalg.norm(p - true, axis=-1))
        out["hold"].append(np.linalg.norm(true - origin, axis=-1))
        out["path_own"].append(path_distance(p[ks], d.position[min(s, len(d.position) - 1) :]))
        shifted = [r + d.position[0] for r in routes[(d.env_id, d.task_id)]]
        out["path_task"].append(nearest_path_distance(p[ks], shifted))
        out["phase"].append(phase_of(s, len(d.position)))
        nxt = next((j for j, v in enumerate(visits[t]) if v > s), None)
        box = d.targets[nxt] if nxt is not None else None
        out["demo_enters"].append(box is not None and bool((box_distance(true, box) == 0).any()))
        out["pred_enters"].append(box is not None and bool((box_distance(p, box) == 0).any()))
        out["pred_min_dist"].append(float(box_distance(p, box).min()) if box is not None else np.nan)
    return {k: np.asarray(v) for k, v in out.items()}


def summarize(e: dict, ks: Sequence[int], mask: np.ndarray) -> dict:
    """The statistics of the frames in ``mask`` (see the module docstring)."""
    if not mask.any():
        return {"frames": 0}
    out: dict = {"frames": int(mask.sum())}
    for j, k in enumerate(ks):
        out[f"err_k{k}_m"] = stats(e["err"][mask, k], 3)
        out[f"hold_still_err_k{k}_m"] = stats(e["hold"][mask, k], 3)
        out[f"path_err_own_k{k}_m"] = stats(e["path_own"][mask, j], 3)
        out[f"path_err_task_k{k}_m"] = stats(e["path_task"][mask, j], 3)
    windows = mask & e["demo_enters"]
    out["windows_demo_enters_next_target"] = int(windows.sum())
    out["pred_enters_next_target"] = pct(e["pred_enters"][windows])
    out["pred_min_dist_to_next_target_m"] = stats(e["pred_min_dist"][windows], 3)
    return out


def openloop(
    policy,
    processor,
    demos: Demonstrations,
    meta: dict[int, Demo],
    keys: np.ndarray,
    formulas: Sequence[str] | None,
    seed: int,
) -> dict:
    """Chunk errors, path errors, next-target entries and the noise spread, per phase, on frames ``keys``."""
    pred = sample_chunks(policy, processor, demos, keys, formulas, seed, draw=0)
    again = sample_chunks(policy, processor, demos, keys, formulas, seed, draw=1)
    e = frame_errors(pred, keys, demos, meta)
    ks = chunk_indices(pred.shape[1])
    spread = np.linalg.norm(again - pred, axis=-1)[:, ks[-1]]
    out = {"frames": int(len(keys)), "trajectories": len({int(t) for t in keys[:, 0]}), "k": list(ks)}
    for phase in PHASES:
        mask = e["phase"] == phase
        out[phase] = summarize(e, ks, mask) | {f"resample_spread_k{ks[-1]}_m": stats(spread[mask], 3)}
    return out
