"""Fly one or several methods from the same start and seed, then draw the video of their flights."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lvla.demo.flight import Flight, fly_rollout, rho_so_far
from lvla.demo.video import Views, write_video
from lvla.evaluate.rollout import Entry, EvalConfig
from lvla.models.policy import Policy
from lvla.models.processor import Processor
from lvla.scenes.model import Task, Warehouse
from lvla.sim.render import SceneRenderer


@dataclass(frozen=True)
class Scene:
    """The warehouse a demo flies in: its MuJoCo model and its description."""

    xml: str
    warehouse: Warehouse


def own_entry(task: Task, warehouse: Warehouse, formula: str, start: np.ndarray, seed: int) -> Entry:
    """A one-rollout entry for a formula of one's own (entry id -1, split "demo")."""
    targets = np.array([[warehouse.targets[i].lo, warehouse.targets[i].hi] for i in task.target_ids])
    return Entry(-1, "demo", task.task_id, formula, task.instruction, targets, start[None], (int(seed),))


def fly_methods(
    policies: dict[str, tuple[Policy, Processor]],
    scene: Scene,
    entries: list[Entry],
    which: tuple[int, int],
    settings: EvalConfig,
    signals: tuple[str, ...],
) -> list[Flight]:
    """One flight per method, each through eval's closed loop on ``entries`` (rollout ``which`` kept)."""
    return [
        fly_rollout(name, policy, processor, scene.xml, scene.warehouse, entries, which, settings, signals)
        for name, (policy, processor) in policies.items()
    ]


def views_of(flights: Sequence[Flight], scene: Scene, resolution: int, signals: tuple[str, ...]) -> list[Views]:
    """Camera frames at the video's ``resolution`` (rendered again from the recorded states) and ρ so far."""
    out = []
    with SceneRenderer(scene.xml, resolution) as renderer:
        for f in flights:
            frames = renderer.render(f.states)
            out.append(Views(f, frames["ego"], frames["room"], rho_so_far(f.entry.formula, f.positions, signals)))
    return out


def describe(flight: Flight) -> str:
    """The rollout's outcome as eval computes it, in one line."""
    r = flight.record

    def yes(flag: bool) -> str:
        return "yes" if flag else "no"

    return (
        f"{flight.method}: ρ = {r['rho']:+.3f} m, STL Sat {yes(r['stl_sat'])}, NL task {yes(r['nl_task'])}, "
        f"collision {yes(r['collision'])}"
    )


def demo_video(
    flights: Sequence[Flight], scene: Scene, rate_hz: float, out: Path, resolution: int, fps: float, signals
) -> int:
    """Write the video of ``flights`` to ``out``; returns its frame count."""
    return write_video(views_of(flights, scene, resolution, signals), scene.warehouse, rate_hz, out, fps)
