"""Training data of the post-training stages: rendered observations, action chunks, samples.

An action chunk at decision step τ is the demonstration's next K positions, s_{τ+1..τ+K}
(absolute positions, the paper's actions); a chunk reaching past the end holds the final rest
state, as the monitor's episodes do. Observations exist at the rendered steps only (every
``render.stride``), so every sample's τ is one of them.

Sample sets:
* behaviour cloning on all demonstrations D (``base``): every (trajectory, rendered step);
* D⁺ (STL-SFT and friends): every (trajectory, formula, τ ∈ W_i) row of the curate stage; ours, off by default
  (``shared_starts``): at τ = 0 each row's chunk also labels the starts of other rollouts of its comparable group,
  so one observation carries different chunks under different φ and only φ says which (issue 32); with
  ``shared_gap`` also at the later window starts where the two rollouts still fly within that gap;
* P (IPO): pairs, whose windows are drawn at training time from the satisfying rollout's steps.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq
import torch

from lvla.artifacts import read_table
from lvla.crate.tables import TRAJECTORIES_SCHEMA, column_arrays
from lvla.curate.tables import DEMOS_SCHEMA, PAIRS_SCHEMA
from lvla.errors import ArtifactError
from lvla.models.processor import Normalizer, Processor, state_features
from lvla.scenes.model import Warehouse
from lvla.scenes.tables import read_scenes
from lvla.seeds import derive_seed
from lvla.sim.episode import held
from lvla.sim.tables import images_of, shard_paths
from lvla.stl.tables import BANK_SCHEMA


@dataclass
class Demonstrations:
    """Everything a training step reads, indexed by trajectory id."""

    positions: dict[int, np.ndarray]  # traj_id -> (n, 3)
    instructions: dict[int, str]  # traj_id -> NL task text
    warehouses: dict[int, Warehouse]  # traj_id -> the warehouse it flies in
    frame_index: dict[tuple[int, int], int]  # (traj_id, step) -> row of the arrays below
    ego: np.ndarray  # (F, R, R, 3) uint8
    room: np.ndarray
    states: np.ndarray  # (F, 7)
    formulas: dict[int, str]  # formula_id -> text
    chunk: int  # K
    episode_steps: int  # samples per evaluated episode (the smooth term's trajectories)

    def __post_init__(self) -> None:
        self._steps: dict[int, list[int]] = {}
        for t, s in sorted(self.frame_index):
            self._steps.setdefault(t, []).append(s)

    def steps_of(self, traj_id: int) -> list[int]:
        """Rendered decision steps of a trajectory, ascending (its hover phase included)."""
        return self._steps[traj_id]

    def flight_steps_of(self, traj_id: int) -> list[int]:
        """Rendered decision steps of a trajectory's flight (before it rests at its last sample)."""
        return [s for s in self._steps[traj_id] if s < len(self.positions[traj_id])]

    def comparable_steps(self, pos: int, neg: int, max_gap: float | None, horizon: int | None = None) -> list[int]:
        """Candidates for W_i: the satisfying rollout's flight steps where the violating one is within ``max_gap``
        metres (None: every flight step), or the closest step if none is. a⁻ is scored in the context o⁺, as an
        offset from p⁺_τ, so far from p⁺_τ it lies outside anything the policy was trained on. ``horizon`` (ours)
        keeps only the steps up to it, where the two rollouts start alike and φ, not o⁺, decides the chunk."""
        steps = self.flight_steps_of(pos)
        if horizon is not None:
            steps = [s for s in steps if s <= horizon] or steps[:1]
        if max_gap is None:
            return steps
        gaps = [float(np.linalg.norm(self.position_at(neg, s) - self.position_at(pos, s))) for s in steps]
        near = [s for s, g in zip(steps, gaps, strict=True) if g <= max_gap]
        return near or [steps[int(np.argmin(gaps))]]

    def position_at(self, traj_id: int, step: int) -> np.ndarray:
        """(3,): the position at ``step``, the final state held past the end."""
        pos = self.positions[traj_id]
        return pos[min(int(step), len(pos) - 1)]

    def chunk_at(self, traj_id: int, step: int) -> np.ndarray:
        """(K, 3): positions after ``step``, the final state held past the end."""
        return held(self.positions[traj_id], self.chunk, start=step + 1)

    def episode(self, traj_id: int) -> np.ndarray:
        """(episode_steps, 3): the demonstration held at its last sample (what ρ was computed on)."""
        return held(self.positions[traj_id], self.episode_steps)

    def observations(self, traj_ids: Sequence[int], steps: Sequence[int]) -> tuple[np.ndarray, ...]:
        """Ego frames, room frames, raw states (x, y, z, ψ, vx, vy, vz) for (traj_id, step) pairs."""
        rows = np.array([self.frame_index[(int(t), int(s))] for t, s in zip(traj_ids, steps, strict=True)])
        return self.ego[rows], self.room[rows], self.states[rows]

    def observed(
        self,
        processor: Processor,
        traj_ids: Sequence[int],
        steps: Sequence[int],
        formulas: Sequence[str] | None,
        shift: np.ndarray | None = None,
    ) -> dict:
        """The policy's batch (before actions) for (traj_id, step) pairs, conditioned on ``formulas``; ``shift``
        (B, 3) displaces the observed positions (the frames stay as rendered)."""
        ego, room, states = self.observations(traj_ids, steps)
        if shift is not None:
            states = states.copy()
            states[:, :3] += shift
        instructions = [self.instructions[int(t)] for t in traj_ids]
        warehouses = [self.warehouses[int(t)] for t in traj_ids]
        return processor.observations(ego, room, instructions, formulas, states, np.asarray(steps), warehouses)

    def prompt(self, processor: Processor, traj_ids: Sequence[int], formulas: Sequence[str]) -> dict:
        """The instruction and formula entries of :meth:`observed`'s batch for ``traj_ids`` under ``formulas``
        (:meth:`Processor.prompt`): laid over an observation's batch, they score it under other formulas."""
        return processor.prompt([self.instructions[int(t)] for t in traj_ids], formulas)


def load_frames(folder: Path, resolution: int) -> tuple[dict[tuple[int, int], int], np.ndarray, np.ndarray, np.ndarray]:
    """All render shards: ((traj, step) -> row, ego (F, R, R, 3), room, states (F, 7))."""
    ego, room, states, index = [], [], [], {}
    for path in shard_paths(folder):
        table = pq.read_table(path)
        images = images_of(table, resolution)
        cameras = np.asarray(table.column("camera").to_pylist())
        keys = list(zip(table.column("traj_id").to_pylist(), table.column("step").to_pylist(), strict=True))
        state = table.column("state").combine_chunks().values.to_numpy().reshape(-1, 7)
        for camera, out in (("ego", ego), ("room", room)):
            out.append(images[cameras == camera])
        states.append(state[cameras == "ego"])
        for key in (k for k, c in zip(keys, cameras, strict=True) if c == "ego"):
            index[key] = len(index)
    if not index:
        raise ArtifactError(f"no frame shards in {folder}: they are written by stage 'render'; run `dvc repro render`")
    return index, np.concatenate(ego), np.concatenate(room), np.concatenate(states)


def fit_normalizer(demos: Demonstrations, use_time: bool) -> Normalizer:
    """Statistics of every rendered decision step of D: chunk offsets a_k − p_τ and state features."""
    keys = sorted(demos.frame_index)
    offsets = np.stack([demos.chunk_at(t, s) - demos.position_at(t, s) for t, s in keys])
    states = demos.states[[demos.frame_index[k] for k in keys]]
    return Normalizer.fit(offsets, state_features(states, np.array([s for _, s in keys]), use_time))


def bc_samples(demos: Demonstrations) -> np.ndarray:
    """(N, 2) int: every (traj_id, rendered step) of D."""
    return np.array(sorted(demos.frame_index), dtype=np.int64)


def sft_samples(rows: Sequence[tuple[int, int, Sequence[int]]], demos: Demonstrations) -> np.ndarray:
    """(N, 3) int: (traj_id, step, formula_id) for every D⁺ row and window start with rendered frames."""
    out = [(t, int(s), f) for t, f, starts in rows for s in starts if (t, int(s)) in demos.frame_index]
    return np.array(out, dtype=np.int64).reshape(-1, 3)


def pair_windows(pos_steps: Sequence[int], n_windows: int, generator: torch.Generator) -> list[int]:
    """W_i: ``n_windows`` of the satisfying rollout's rendered steps, without replacement when possible."""
    steps = list(pos_steps)
    if len(steps) >= n_windows:
        picks = torch.randperm(len(steps), generator=generator)[:n_windows]
    else:
        picks = torch.randint(len(steps), (n_windows,), generator=generator)
    return sorted(steps[int(i)] for i in picks)


def read_demonstrations(
    trajectories: Path,
    envs: Path,
    tasks: Path,
    bank: Path,
    frames: Path,
    resolution: int,
    chunk: int,
    episode_steps: int,
) -> Demonstrations:
    """D with its rendered observations, every trajectory's warehouse and instruction, the bank's formula texts."""
    table = read_table(trajectories, TRAJECTORIES_SCHEMA, "crate")
    ids = table.column("traj_id").to_pylist()
    scenes = read_scenes(envs, tasks)
    keys = list(zip(table.column("env_id").to_pylist(), table.column("task_id").to_pylist(), strict=True))
    formulas = read_table(bank, BANK_SCHEMA, "formulas", columns=["formula_id", "text"]).to_pandas()
    index, ego, room, states = load_frames(frames, resolution)
    return Demonstrations(
        dict(zip(ids, column_arrays(table, "position"), strict=True)),
        {i: scenes.task(*k).instruction for i, k in zip(ids, keys, strict=True)},
        {i: scenes.warehouses[k[0]] for i, k in zip(ids, keys, strict=True)},
        index,
        ego,
        room,
        states,
        dict(zip(formulas.formula_id, formulas.text, strict=True)),
        chunk,
        episode_steps,
    )


def nearest_in_group(rows: Sequence[tuple[int, int, int]], demos: Demonstrations, n: int) -> list[list[int]]:
    """For each row (traj, formula, group): the ``n`` other rollouts of its group (those in D⁺ with a start frame)
    whose starts lie nearest its own, ties in first-seen order; none where the row's own start is not rendered."""
    members: dict[int, list[int]] = {}
    for t, _, g in rows:
        if (t, 0) in demos.frame_index and t not in members.setdefault(g, []):
            members[g].append(t)
    out = []
    for t, _, g in rows:
        others = [c for c in members.get(g, []) if c != t] if (t, 0) in demos.frame_index else []
        gaps = [float(np.linalg.norm(demos.position_at(c, 0) - demos.position_at(t, 0))) for c in others]
        out.append([others[i] for i in np.argsort(gaps, kind="stable")[:n]])
    return out


def shared_start_samples(rows: Sequence[tuple[int, int, int]], near: list[list[int]]) -> np.ndarray:
    """(M, 4) int: (context traj, 0, formula_id, label traj) for each D⁺ row (traj, formula, group) and the
    rollouts of its group whose starts lie nearest its own (``near``, from :func:`nearest_in_group`). The label is
    the row's chunk as an offset from its own start, flown from the context's start: at τ = 0 the group's rollouts
    hover alike, so the chunk a context should get is decided by φ alone, not by where the flight already is."""
    out = [(c, 0, f, t) for (t, f, _), others in zip(rows, near, strict=True) for c in others]
    return np.array(out, dtype=np.int64).reshape(-1, 4)


def shared_window_samples(
    rows: Sequence[tuple[int, int, int, Sequence[int]]], demos: Demonstrations, gap: float, near: list[list[int]]
) -> np.ndarray:
    """(M, 4) int: (context traj, τ, formula_id, label traj) past the start: for each D⁺ row (traj, formula, group,
    window starts) and each rollout of its group whose start lies nearest its own (``near``), every window start
    τ > 0 where that rollout is within ``gap`` metres of the row's (ours). Where two rollouts of a group still fly
    together the context cannot tell their futures apart, so as at the start only φ can; the label is the row's
    chunk as an offset from its own p_τ, flown from the context's."""
    out = []
    for (t, f, _, starts), others in zip(rows, near, strict=True):
        for c in others:
            out += [(c, int(s), f, t) for s in starts if s > 0 and _together(demos, c, t, int(s), gap)]
    return np.array(out, dtype=np.int64).reshape(-1, 4)


def _together(demos: Demonstrations, context: int, label: int, step: int, gap: float) -> bool:
    """Whether ``context`` has a frame at ``step`` and flies within ``gap`` metres of ``label`` there."""
    if (context, step) not in demos.frame_index:
        return False
    return float(np.linalg.norm(demos.position_at(context, step) - demos.position_at(label, step))) <= gap


def read_d_plus(
    demos: Path, data: Demonstrations, shared_starts: int = 0, shared_weight: int = 1, shared_gap: float | None = None
) -> np.ndarray:
    """The D⁺ samples (traj_id, step, formula_id) of the curate stage's demos table; with ``shared_starts`` (ours)
    also the shared-start samples (and, with ``shared_gap``, the shared windows past the start), each
    ``shared_weight`` times (so a batch draws them that much more often), every row then (context traj, step,
    formula_id, label traj)."""
    rows = read_table(demos, DEMOS_SCHEMA, "curate").to_pylist()
    samples = sft_samples([(r["traj_id"], r["formula_id"], r["window_starts"]) for r in rows], data)
    if not shared_starts:
        return samples
    own = np.concatenate([samples, samples[:, :1]], axis=1)  # the label is the context's own chunk
    keyed = [(r["traj_id"], r["formula_id"], r["group_id"]) for r in rows]
    near = nearest_in_group(keyed, data, shared_starts)  # once: both samplers label from the same neighbours
    shared = shared_start_samples(keyed, near)
    if shared_gap is not None:
        windows = [(*key, r["window_starts"]) for key, r in zip(keyed, rows, strict=True)]
        shared = np.concatenate([shared, shared_window_samples(windows, data, shared_gap, near)])
    return np.concatenate([own, np.tile(shared, (shared_weight, 1))])


def formula_swaps(objective: str, data: np.ndarray, demos: Path) -> dict[int, np.ndarray]:
    """Per rollout, the formulas φ̃ that the formula-swap terms (ours) score its chunks under: in Stage 2 (``ipo``,
    ``data`` the training pairs) those under which it is some pair's p⁻ (:func:`violated_formulas`), in flow
    matching those of its formula-groups it does not satisfy (:func:`unsatisfied_in_group`, from the ``demos``
    table). One place builds both, so the two terms draw φ̃ from tables of one meaning: what the rollout fails."""
    return violated_formulas(data) if objective == "ipo" else unsatisfied_in_group(demos)


def violated_formulas(pairs: np.ndarray) -> dict[int, np.ndarray]:
    """Per rollout, the formulas it clearly violates (ρ ≤ −ε⁻): those under which it is some pair's p⁻."""
    out: dict[int, set[int]] = {}
    for _, neg, formula in pairs:
        out.setdefault(int(neg), set()).add(int(formula))
    return {t: np.array(sorted(f)) for t, f in out.items()}


def unsatisfied_in_group(demos: Path) -> dict[int, np.ndarray]:
    """Per rollout of D⁺, the formulas of its formula-groups that it does not clearly satisfy (no D⁺ row of its own
    under them): by rule F each such formula has a violating member, and the rollout is one unless ambiguous."""
    rows = read_table(demos, DEMOS_SCHEMA, "curate", columns=["traj_id", "formula_id", "group_id"]).to_pylist()
    in_group: dict[int, set[int]] = {}
    own: dict[int, set[int]] = {}
    groups: dict[int, set[int]] = {}
    for r in rows:
        in_group.setdefault(r["group_id"], set()).add(r["formula_id"])
        own.setdefault(r["traj_id"], set()).add(r["formula_id"])
        groups.setdefault(r["traj_id"], set()).add(r["group_id"])
    out = {}
    for t, gs in groups.items():
        left = set().union(*(in_group[g] for g in gs)) - own[t]
        if left:
            out[t] = np.array(sorted(left))
    return out


def split_pairs(pairs: Path, seed: int, held_out: float) -> tuple[np.ndarray, np.ndarray]:
    """(training pairs, held-out pairs) of P as (pos, neg, formula) rows; each pair is held out by its own seeded
    draw (not by position), so the split does not change when other pairs are added or removed."""
    table = read_table(pairs, PAIRS_SCHEMA, "curate").to_pandas()
    rows = table[["pos_traj_id", "neg_traj_id", "formula_id"]].to_numpy()
    draw = np.array([derive_seed(seed, "train", "held_out_pair", p) / 2**64 for p in table.pair_id])
    held = draw < held_out
    return rows[~held], rows[held]
