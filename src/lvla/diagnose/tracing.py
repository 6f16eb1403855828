"""The eval's simulator, also naming what the drone touched.

:class:`TracingSimulator` runs :class:`~lvla.sim.simulator.BatchSimulator`'s own step unchanged (so its
trajectories, headings, commands and collision flags are bit-identical) and records, per rollout and
step, the kinds of the geoms in contact with the drone's collision cylinder.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from lvla.sim.render import mujoco
from lvla.sim.simulator import BatchSimulator, SimConfig

KINDS = ("floor", "wall", "ceiling", "obstacle", "other")


def geom_kind(name: str) -> str:
    """floor | wall | ceiling | obstacle | other, from the geom names of :mod:`lvla.scenes.mjcf`."""
    if name == "floor":
        return "floor"
    if name == "wall_ceiling":
        return "ceiling"
    if name.startswith("wall_"):
        return "wall"
    if name.startswith("obstacle_"):
        return "obstacle"
    return "other"


class TracingSimulator(BatchSimulator):
    """A :class:`BatchSimulator` whose ``touched[b][i]`` holds the geom kinds hit during step i of rollout b."""

    def __init__(self, xml: str, settings: SimConfig, resolution: int | None = None) -> None:
        super().__init__(xml, settings, resolution)
        names = [mujoco.mj_id2name(self.model, mujoco.mjtObj.mjOBJ_GEOM, i) or "" for i in range(self.model.ngeom)]
        self.kinds = [geom_kind(n) for n in names]
        self._hit: set[str] = set()

    def reset(self, starts: np.ndarray, seeds: Sequence[int]) -> None:
        super().reset(starts, seeds)
        self.touched: list[list[tuple[str, ...]]] = [[] for _ in self.datas]

    def _step(self, b: int, target: np.ndarray) -> bool:
        self._hit = set()
        collided = super()._step(b, target)
        self.touched[b].append(tuple(sorted(self._hit)))
        return collided

    def _in_contact(self, data: mujoco.MjData) -> bool:
        contacts = data.contact[: data.ncon]
        g1, g2 = np.asarray(contacts.geom1), np.asarray(contacts.geom2)
        hit = (g1 == self.drone_geom) | (g2 == self.drone_geom)
        others = np.where(g1[hit] == self.drone_geom, g2[hit], g1[hit])
        self._hit.update(self.kinds[int(g)] for g in others)
        return bool(np.any(hit))

    def command_array(self) -> np.ndarray:
        """(B, t+1, 3): the start, then every commanded position."""
        return np.array([np.stack(c) for c in self.commands])
