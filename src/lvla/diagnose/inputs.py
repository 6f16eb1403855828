"""The artifacts a diagnosis reads, from explicit paths, exactly as ``train@<method>`` and ``eval@<method>`` do.

:func:`read_inputs` gives the scenes, every demonstration with its task's target boxes, the evaluation
entries (:func:`lvla.evaluate.entries.read_entries`: the eval's seeds) and each warehouse's MJCF. The rendered
frames (:func:`lvla.train.data.read_demonstrations`) are read only by the diagnostics that need them.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lvla.artifacts import read_table
from lvla.crate.tables import TRAJECTORIES_SCHEMA, column_arrays
from lvla.curate.tables import DEMOS_SCHEMA
from lvla.errors import ParamsError
from lvla.evaluate.entries import read_entries
from lvla.evaluate.rollout import Entry
from lvla.scenes.mjcf import read_mjcf
from lvla.scenes.tables import Scenes, read_scenes
from lvla.stl.tables import BANK_SCHEMA


@dataclass(frozen=True)
class Demo:
    """One CRATE demonstration: its ids, task family, positions (the commands, 10 Hz) and target boxes in order."""

    traj_id: int
    env_id: int
    task_id: int
    family: str
    position: np.ndarray  # (n, 3)
    targets: np.ndarray  # (k, 2, 3)


@dataclass(frozen=True)
class Inputs:
    """Scenes, demonstrations by id, evaluation entries by warehouse, MJCF text by warehouse."""

    scenes: Scenes
    demos: dict[int, Demo]
    entries: dict[int, list[Entry]]
    mjcf: dict[int, str]

    def family(self, env_id: int, task_id: int) -> str:
        """The task family of a warehouse's task."""
        return self.scenes.task(env_id, task_id).family


def task_targets(scenes: Scenes, env_id: int, task_id: int) -> np.ndarray:
    """(k, 2, 3) target boxes of a task in visiting order (as :func:`read_entries` builds them)."""
    w, task = scenes.warehouses[int(env_id)], scenes.task(env_id, task_id)
    return np.array([[w.targets[i].lo, w.targets[i].hi] for i in task.target_ids], dtype=float)


def read_demos(trajectories: Path, scenes: Scenes) -> dict[int, Demo]:
    """Every demonstration of stage ``crate`` with its task's family and targets."""
    table = read_table(trajectories, TRAJECTORIES_SCHEMA, "crate")
    cols = table.select(["traj_id", "env_id", "task_id"]).to_pydict()
    rows = zip(cols["traj_id"], cols["env_id"], cols["task_id"], column_arrays(table, "position"), strict=True)
    return {t: Demo(t, e, k, scenes.task(e, k).family, p, task_targets(scenes, e, k)) for t, e, k, p in rows}


def read_inputs(envs: Path, tasks: Path, trajectories: Path, entries: Path, bank: Path, mjcf: Path) -> Inputs:
    """Everything but the frames: scenes, demonstrations, entries (the eval's seeds) and MJCF models."""
    scenes = read_scenes(envs, tasks)
    per_env = read_entries(entries, scenes, bank)
    return Inputs(scenes, read_demos(trajectories, scenes), per_env, {e: read_mjcf(mjcf, e) for e in scenes.warehouses})


def entry_subset(inputs: Inputs, n: int | None, split: str | None = None) -> dict[int, list[Entry]]:
    """``n`` entries (all for None) of ``split`` (all splits for None), taken round-robin over the task families
    in entry-id order, by warehouse in the eval's order; the same ``n`` and split always give the same entries.
    A split alone is how a setting is chosen on Seen at a third of the cost."""
    per_env = inputs.entries
    if split is not None:
        known = sorted({e.split for es in per_env.values() for e in es})
        if split not in known:
            raise ParamsError(f"--split: no evaluation entries of split {split!r}; known: {', '.join(known)}")
        per_env = {env: [e for e in es if e.split == split] for env, es in per_env.items()}
        per_env = {env: es for env, es in per_env.items() if es}
    if n is None:
        return per_env
    queues: dict[str, list[tuple[int, int]]] = {}
    for env, e in sorted(((env, e) for env, es in per_env.items() for e in es), key=lambda r: r[1].entry_id):
        queues.setdefault(inputs.family(env, e.task_id), []).append((env, e.entry_id))
    picked: set[tuple[int, int]] = set()
    while len(picked) < n and any(queues.values()):
        for family in sorted(queues):
            if queues[family] and len(picked) < n:
                picked.add(queues[family].pop(0))
    out = {env: [e for e in es if (env, e.entry_id) in picked] for env, es in per_env.items()}
    return {env: es for env, es in out.items() if es}


def formulas_by_trajectory(demos: Path, bank: Path) -> dict[int, str]:
    """Each demonstration's first D⁺ formula (the lowest formula id it is paired with by stage ``curate``): what
    a spec-conditioned policy is shown on its frames in the open-loop and probe diagnostics."""
    rows = read_table(demos, DEMOS_SCHEMA, "curate", columns=["traj_id", "formula_id"]).to_pandas()
    texts = read_table(bank, BANK_SCHEMA, "formulas", columns=["formula_id", "text"]).to_pandas()
    text = dict(zip(texts.formula_id, texts.text, strict=True))
    first = rows.groupby("traj_id").formula_id.min()
    return {int(t): text[int(f)] for t, f in first.items()}


def load_for_diagnosis(checkpoint: Path, stage: str, signals: tuple[str, ...], resolution: int) -> tuple:
    """(policy in eval mode, its processor, the raw checkpoint) as ``eval@<method>`` loads it: one torch thread
    (the eval's floating-point reduction order); refused when trained at another resolution than the frames."""
    import torch

    from lvla.errors import ArtifactError
    from lvla.models.checkpoint import load_policy
    from lvla.models.processor import Processor

    torch.set_num_threads(1)
    policy, normalizer, state = load_policy(checkpoint, stage)
    if policy.cfg.resolution != resolution:
        raise ArtifactError(
            f"{checkpoint} was trained at {policy.cfg.resolution} px but render.resolution is "
            f"{resolution}; rerun `dvc repro {stage}`"
        )
    return policy.eval(), Processor(policy.cfg, normalizer, signals), state
