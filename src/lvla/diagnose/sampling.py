"""Chunks sampled by a policy on rendered demonstration frames, with a seeded noise draw per frame.

The batch is the training batch (:meth:`lvla.train.data.Demonstrations.observed`); the probes replace
one of its parts (the frames shown, the instruction, the warehouse whose asset tokens are given) and
keep everything else, the noise included. Chunks come back in metres, as the simulator would execute
them, from the frame's own state.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import torch

from lvla.diagnose.summary import progress
from lvla.scenes.model import Warehouse
from lvla.seeds import derive_seed
from lvla.train.data import Demonstrations

BATCH = 64


def key_noise(seed: int, keys: np.ndarray, chunk: int, draw: int = 0) -> torch.Tensor:
    """(N, K, 3) flow-matching noise, one seeded stream per (trajectory, step) and ``draw``."""
    out = []
    for t, s in keys:
        g = torch.Generator().manual_seed(derive_seed(seed, "diagnose", "openloop", draw, int(t), int(s)) % 2**63)
        out.append(torch.randn(chunk, 3, generator=g))
    return torch.stack(out) if out else torch.zeros(0, chunk, 3)


def frame_batch(
    processor,
    demos: Demonstrations,
    keys: np.ndarray,
    formulas: Sequence[str] | None,
    ego_rows: np.ndarray | None = None,
    room_rows: np.ndarray | None = None,
    instructions: Sequence[str] | None = None,
    warehouses: Sequence[Warehouse] | None = None,
) -> tuple[dict, np.ndarray]:
    """(the policy's batch, the raw states (N, 7)) for frames ``keys`` (N, 2); a given override replaces the ego
    or room frames (rows of ``demos.ego`` / ``demos.room``), the instructions or the warehouses."""
    traj, steps = keys[:, 0], keys[:, 1]
    ego, room, states = demos.observations(traj, steps)
    if ego_rows is None and room_rows is None and instructions is None and warehouses is None:
        return demos.observed(processor, traj, steps, formulas), states
    ego = ego if ego_rows is None else demos.ego[ego_rows]
    room = room if room_rows is None else demos.room[room_rows]
    instructions = [demos.instructions[int(t)] for t in traj] if instructions is None else list(instructions)
    warehouses = [demos.warehouses[int(t)] for t in traj] if warehouses is None else list(warehouses)
    return processor.observations(ego, room, instructions, formulas, states, steps, warehouses), states


def sample_chunks(
    policy,
    processor,
    demos: Demonstrations,
    keys: np.ndarray,
    formulas: Sequence[str] | None,
    seed: int,
    draw: int = 0,
    noise_scale: float = 1.0,
    **overrides,
) -> np.ndarray:
    """(N, K, 3) chunks in metres for frames ``keys``; ``overrides`` (per-frame arrays or lists) as in
    :func:`frame_batch`. The noise of a frame does not depend on the overrides or on the batch it is in."""
    keys = np.asarray(keys, dtype=np.int64).reshape(-1, 2)
    noise = key_noise(seed, keys, policy.cfg.chunk, draw) * noise_scale
    out = []
    starts = range(0, len(keys), BATCH)
    for a in progress(starts, f"sampling {len(keys)} frames", len(starts)):
        part = slice(a, a + BATCH)
        given = {k: (v[part] if v is not None else None) for k, v in overrides.items()}
        batch, states = frame_batch(processor, demos, keys[part], formulas[part] if formulas else None, **given)
        with torch.no_grad():
            out.append(processor.normalizer.metres(policy.sample_actions(batch, noise=noise[part]), states[:, :3]))
    return np.concatenate(out) if out else np.zeros((0, policy.cfg.chunk, 3))
