"""One demonstration flight: the closed loop of ``eval@<method>``, kept step by step for a video.

The flight runs through :func:`lvla.evaluate.rollout.fly`, the function the evaluation stage runs, on the same
batch the stage would fly (a replayed entry flies with every entry of its warehouse, as ``eval`` does, since a
batched matrix product rounds differently at another batch size), with one torch thread as in the stage's jobs.
What the video adds (larger camera frames, ρ so far) is computed afterwards from the recorded states, so it
cannot change the flight.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from lvla.evaluate import rollout
from lvla.evaluate.metrics import visit_steps
from lvla.models.policy import Policy
from lvla.models.processor import Processor
from lvla.scenes.model import Warehouse
from lvla.sim.episode import held
from lvla.sim.simulator import BatchSimulator
from lvla.stl.robustness import robustness


@dataclass(frozen=True)
class Flight:
    """What one rollout did: its states, the chunks it was given, and the record ``eval`` writes for it."""

    method: str
    entry: rollout.Entry
    start: int
    states: np.ndarray  # (H+1, 4): x, y, z, yaw after each step (s_0 first)
    collisions: np.ndarray  # (H,) bool: contact during step t+1
    queries: list[tuple[int, np.ndarray]]  # (query step, its chunk (K, 3) in metres)
    record: dict  # rho, stl_sat, nl_task, collision, ... as eval@<method> writes them

    @property
    def positions(self) -> np.ndarray:
        return self.states[:, :3]

    def visits(self) -> list[int]:
        """The step at which each target of the task was entered, in order (fewer when the task failed)."""
        return visit_steps(self.positions, self.entry.targets)

    def chunk_at(self, step: int) -> np.ndarray:
        """The chunk being executed at ``step``: the last one queried at or before it."""
        return next(chunk for at, chunk in reversed(self.queries) if at <= step)


def fly_rollout(
    method: str,
    policy: Policy,
    processor: Processor,
    xml: str,
    warehouse: Warehouse,
    entries: list[rollout.Entry],
    which: tuple[int, int],
    settings: rollout.EvalConfig,
    signals: tuple[str, ...],
) -> Flight:
    """Fly ``entries`` (one warehouse) as ``eval@<method>`` does and keep rollout ``which`` = (entry_id, start)."""
    flat = rollout.flatten_entries(entries)
    k = next((k for k, (e, i) in enumerate(flat) if (e.entry_id, i) == which), None)
    if k is None:
        raise ValueError(f"no rollout (entry {which[0]}, start {which[1]}) among the entries flown")
    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # eval's jobs run one thread each: the same reduction order, the same flight
    sim = BatchSimulator(xml, settings.sim, resolution=settings.resolution)
    try:
        with torch.no_grad():
            queries = rollout.fly(policy, processor, sim, warehouse, entries, settings)
        trajectory = sim.trajectory()[k]
        states = np.column_stack([trajectory, np.asarray(sim.yaws[k])])
        collisions = np.asarray(sim.collisions[k], dtype=bool)
    finally:
        sim.close()
        torch.set_num_threads(threads)
    entry, start = flat[k]
    # The record eval writes, by eval's own function (ρ on the entry's formula, the ordered visits, contacts).
    record = rollout._record(entry, start, trajectory, list(collisions), signals)
    return Flight(method, entry, start, states, collisions, [(at, c[k]) for at, c in queries], record)


def rho_so_far(formula: str, positions: np.ndarray, signals: tuple[str, ...]) -> np.ndarray:
    """(T,) ρ of ``formula`` on the flight up to each step, held at that step's state for the rest of the episode:
    what ρ would be if the drone hovered from there on (the last value is the flight's own ρ)."""
    steps = len(positions)
    held_flights = np.stack([held(positions[: t + 1], steps) for t in range(steps)])
    return robustness([formula], held_flights, signals)[:, 0]
