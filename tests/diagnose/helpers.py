"""Small hand-built inputs for the diagnostics' tests: one or two warehouses, straight demonstrations, stubs."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import torch

from lvla.diagnose.inputs import Demo, Inputs
from lvla.evaluate.rollout import Entry, EvalConfig
from lvla.scenes.model import Task
from lvla.scenes.tables import Scenes
from lvla.sim.model import complete_mjcf
from lvla.train.data import Demonstrations
from tests.defaults import sim_config
from tests.sim.scenes import one_box
from tests.train.toy import CFG as TOY

GOAL = np.array([[2.2, 3.7, 1.0], [2.6, 4.3, 1.5]])  # one_box's target 1, in front of the red crate
PAD = np.array([[0.8, 3.8, 1.3], [1.2, 4.2, 1.5]])  # the start pad, target 0
CFG = replace(TOY, spec_input="none")  # the toy policy, STL-blind (as base)
FAMILY_TASKS = {"reach": (0, (1,)), "reach_two": (1, (1, 0)), "reverse_two": (5, (0, 1))}


def warehouses() -> dict:
    """Warehouse 0 is one_box; warehouse 1 has its crate elsewhere (other asset tokens, other pixels)."""
    return {0: one_box(), 1: replace(one_box(lo=(5.0, 1.0, 0.0), hi=(6.0, 2.0, 2.0)), env_id=1)}


def scenes() -> Scenes:
    """Both warehouses with three tasks each: reach the goal; goal then pad; pad then goal."""
    tasks = {}
    for env in (0, 1):
        for family, (task_id, ids) in FAMILY_TASKS.items():
            names = {0: "the start pad", 1: "the front of the red crate"}
            text = "fly to " + ", then to ".join(names[i] for i in ids)
            tasks[(env, task_id)] = Task(env, task_id, family, ids, text)
    return Scenes(warehouses(), tasks)


def straight(start: tuple, end: tuple, n: int) -> np.ndarray:
    return np.linspace(start, end, n)


def inputs(demos: dict[int, Demo], entries: dict[int, list[Entry]] | None = None) -> Inputs:
    s = scenes()
    return Inputs(s, demos, entries or {}, {e: complete_mjcf(w) for e, w in s.warehouses.items()})


def settings(steps: int = 40, apq: int = 5, sigma_w: float = 0.0, resolution: int = 16) -> EvalConfig:
    return EvalConfig(steps, apq, resolution, sim_config(sigma_w=sigma_w))


def frame_set(seed: int = 0, hover_step: int = 35) -> tuple[Demonstrations, dict[int, Demo]]:
    """Six straight 30-sample demonstrations (three per warehouse: reach, reach_two, reverse_two), frames at
    steps 0, 10, 20 of the flight and one hover frame; their meta with a target box (±0.2 m) around each end point."""
    rng = np.random.default_rng(seed)
    positions, index, images, states, meta = {}, {}, [], [], {}
    s = scenes()
    for traj in range(6):
        env, family = traj // 3, ("reach", "reach_two", "reverse_two")[traj % 3]
        task_id = FAMILY_TASKS[family][0]
        end = np.array([2.4, 1.0 + 0.3 * traj, 1.2])
        positions[traj] = straight((1.0, 1.0 + 0.3 * traj, 1.4), end, 30)
        meta[traj] = Demo(traj, env, task_id, family, positions[traj], np.array([[end - 0.2, end + 0.2]]))
        for step in (0, 10, 20, hover_step):
            index[(traj, step)] = len(index)
            images.append(rng.integers(0, 255, (16, 16, 3), dtype=np.uint8))
            p = positions[traj][min(step, 29)]
            states.append(np.concatenate([p, [0.0], np.zeros(3) if step >= 29 else [0.5, 0.0, -0.03]]))
    ego = np.stack(images)
    demos = Demonstrations(
        positions,
        {t: s.task(m.env_id, m.task_id).instruction for t, m in meta.items()},
        {t: s.warehouses[m.env_id] for t, m in meta.items()},
        index,
        ego,
        ego[:, ::-1].copy(),
        np.stack(states),
        {},
        CFG.chunk,
        40,
    )
    return demos, meta


class Replay(torch.nn.Module):
    """A policy stub that returns given normalised chunks in order, cycling (two passes give the same chunks)."""

    def __init__(self, actions: torch.Tensor) -> None:
        super().__init__()
        self.cfg, self.actions, self.at = CFG, actions, 0

    def sample_actions(self, batch: dict, noise: torch.Tensor, guidance: float = 1.0) -> torch.Tensor:
        n = noise.shape[0]
        out = self.actions[self.at : self.at + n]
        self.at = (self.at + n) % len(self.actions)
        return out


class Blind(torch.nn.Module):
    """A policy stub whose chunk depends on the noise, the state and the instruction only (never the images or
    the scene tokens)."""

    def __init__(self) -> None:
        super().__init__()
        self.cfg = CFG

    def sample_actions(self, batch: dict, noise: torch.Tensor, guidance: float = 1.0) -> torch.Tensor:
        text = batch["text_ids"].float().mean(dim=1, keepdim=True)[:, :, None]
        return noise + batch["state"][:, None, :3] + 0.01 * text
