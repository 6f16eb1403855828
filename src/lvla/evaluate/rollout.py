"""Closed-loop rollouts of a policy in the MuJoCo simulator, batched per warehouse.

Every rollout starts at one of its entry's initial states; the policy is queried on the latest
observation (both cameras, the instruction, the formula, the drone state), the first
``actions_per_query`` actions of its chunk are executed at 10 Hz, and it is queried again, until
``episode_steps`` steps have run. All rollouts of one warehouse advance together: one batched
policy call per query round. The flow-matching noise of each rollout comes from its own seed, so
a rollout does not depend on which others share its batch (up to floating-point summation order
in batched matrix products).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import torch

from lvla.evaluate.metrics import ordered_visits
from lvla.models.policy import Policy
from lvla.models.processor import Processor
from lvla.scenes.model import Warehouse
from lvla.sim.simulator import BatchSimulator, SimConfig
from lvla.stl.robustness import robustness


@dataclass(frozen=True)
class EvalConfig:
    """How one closed-loop rollout runs: H steps, the actions executed per query, the cameras, the simulator."""

    episode_steps: int  # H: the rollout is s_0 .. s_H
    actions_per_query: int
    resolution: int  # camera frames (px)
    sim: SimConfig
    noise_scale: float = 1.0  # ours: the flow-matching noise ε is drawn from N(0, noise_scale² I) (1: the paper)
    guidance: float = 1.0  # ours: classifier-free guidance weight w on φ (Policy.sample_actions; 1: the paper)

    @classmethod
    def from_params(cls, params: Any) -> EvalConfig:
        """Episodes of ``monitor.episode_steps`` samples (the monitor's episodes), the ``sim`` simulator at
        ``rate_hz``, frames at ``render.resolution`` (what the policy was trained on)."""
        return cls(
            params.monitor.episode_steps - 1,
            params.eval.actions_per_query,
            params.render.resolution,
            SimConfig.from_params(params.sim, params.rate_hz),
            params.eval.noise_scale,
            params.eval.guidance,
        )


@dataclass(frozen=True)
class Entry:
    """One evaluation entry of one warehouse, with its N initial states and their seeds."""

    entry_id: int
    split: str
    task_id: int
    formula: str
    instruction: str
    targets: np.ndarray  # (k, 2, 3) target boxes in visiting order
    starts: np.ndarray  # (N, 3)
    seeds: tuple[int, ...]  # one per initial state
    given_formula: str | None = None  # the formula the policy is given, if not its own (lvla.evaluate.counterfactual)

    @property
    def prompt_formula(self) -> str:
        """The formula the policy reads; ρ is always computed on :attr:`formula`."""
        return self.formula if self.given_formula is None else self.given_formula


def _states(sim: BatchSimulator) -> np.ndarray:
    """(B, 7): position, heading and the commanded velocity over the last step (what training frames hold)."""
    return np.concatenate([sim.states, sim.velocities], axis=1)


def flatten_entries(entries: list[Entry]) -> list[tuple[Entry, int]]:
    """(entry, start index) of every rollout of ``entries``, in the batch's order."""
    return [(e, i) for e in entries for i in range(len(e.starts))]


def fly(
    policy: Policy,
    processor: Processor,
    sim: BatchSimulator,
    warehouse: Warehouse,
    entries: list[Entry],
    s: EvalConfig,
) -> list[tuple[int, np.ndarray]]:
    """The closed loop: reset ``sim`` to every entry's starts and seeds, query the policy on the latest observation,
    execute the first ``actions_per_query`` actions of its chunk, until ``episode_steps`` steps have run.

    Returns (query step, chunks (B, K, 3) in metres) of every query. ``s.noise_scale`` scales the flow-matching
    noise the Euler integration starts from (1: as trained, the paper); ``s.guidance`` is the classifier-free guidance
    weight on φ (1: none, the paper).
    """
    flat = flatten_entries(entries)
    seeds = [e.seeds[i] for e, i in flat]
    sim.reset(np.stack([e.starts[i] for e, i in flat]), seeds)
    generators = [torch.Generator().manual_seed(int(seed) % 2**63) for seed in seeds]
    instructions, formulas = [e.instruction for e, _ in flat], [e.prompt_formula for e, _ in flat]
    policy.eval()
    done, queries = 0, []
    while done < s.episode_steps:
        obs = sim.observe()
        states = _states(sim)
        batch = processor.observations(
            obs["ego"], obs["room"], instructions, formulas, states, np.full(len(flat), done), [warehouse] * len(flat)
        )
        noise = torch.stack([torch.randn(policy.cfg.chunk, 3, generator=g) for g in generators]) * s.noise_scale
        chunk = processor.normalizer.metres(
            policy.sample_actions(batch, noise=noise, guidance=s.guidance), states[:, :3]
        )
        n = min(s.actions_per_query, s.episode_steps - done)
        sim.execute(chunk[:, :n])
        queries.append((done, chunk))
        done += n
    return queries


def rollout_warehouse(
    policy: Policy,
    processor: Processor,
    xml: str,
    warehouse: Warehouse,
    entries: list[Entry],
    s: EvalConfig,
    signals: tuple[str, ...],
) -> list[dict]:
    """One record per rollout: ids, ρ, STL satisfied, NL task success, collision, safe, trajectory."""
    sim = BatchSimulator(xml, s.sim, resolution=s.resolution)
    fly(policy, processor, sim, warehouse, entries, s)
    trajectories = sim.trajectory()
    sim.close()
    flat = flatten_entries(entries)
    return [_record(e, i, trajectories[k], sim.collisions[k], signals) for k, (e, i) in enumerate(flat)]


def _record(entry: Entry, start: int, trajectory: np.ndarray, collisions: list[bool], signals: tuple[str, ...]) -> dict:
    rho = float(robustness([entry.formula], trajectory[None], signals)[0, 0])
    task = ordered_visits(trajectory, entry.targets)
    collided = bool(any(collisions))
    return {
        "entry_id": entry.entry_id,
        "split": entry.split,
        "start": start,
        "seed": int(entry.seeds[start]),
        "rho": rho,
        "stl_sat": rho >= 0.0,
        "nl_task": task,
        "collision": collided,
        "safe": task and not collided,
        "first_collision": int(np.argmax(collisions)) if collided else -1,
        "trajectory": trajectory,
    }
