"""A tiny in-memory training set and policy for the post-training tests."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from lvla.models.policy import PolicyConfig
from lvla.models.processor import Normalizer
from lvla.train.data import Demonstrations
from tests.defaults import encoder_config, policy_config
from tests.sim.scenes import one_box

CFG = policy_config(
    resolution=16,
    width=16,
    expert_width=16,
    layers=1,
    heads=2,
    head_dim=8,
    chunk=6,
    actions_per_token=2,
    inference_steps=2,
    max_instruction_tokens=16,
    max_formula_tokens=48,
    encoder=encoder_config(width=8, layers=1, out_dim=8),
)
FORMULAS = {0: "eventually[0:20](x >= 2.0)", 1: "always[0:30](z <= 1.5)"}
NORM = Normalizer(
    (0.0, 0.0, 0.0), (0.5, 0.5, 0.2), (1.5, 1.0, 1.0, 0, 1, 0, 0, 0, 20), (1.0, 1.0, 0.5, 1, 1, 1, 1, 1, 20)
)


def demonstrations(seed: int = 0) -> Demonstrations:
    rng = np.random.default_rng(seed)
    positions, index, frames, states = {}, {}, [], []
    for traj in range(6):
        end = np.array([2.5 if traj % 2 else 0.5, 1.0, 1.0 + 0.2 * traj])
        positions[traj] = np.linspace([0.5, 1.0, 1.0], end, 30)
        for step in (0, 10, 20):
            index[(traj, step)] = len(index)
            frames.append(rng.integers(0, 255, (16, 16, 3), dtype=np.uint8))
            states.append(np.concatenate([positions[traj][step], [0.0, 0.1, 0.0, 0.0]]))
    frames_arr = np.stack(frames)
    instructions, warehouses = dict.fromkeys(positions, "fly to the red crate"), dict.fromkeys(positions, one_box())
    return Demonstrations(
        positions,
        instructions,
        warehouses,
        index,
        frames_arr,
        frames_arr[:, ::-1].copy(),
        np.stack(states),
        FORMULAS,
        CFG.chunk,
        40,
    )


def config(**overrides: object) -> PolicyConfig:
    return replace(CFG, **overrides)
