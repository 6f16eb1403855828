"""Data model of the ``scenes`` stage: frozen dataclasses for specs, warehouses, targets and tasks.

Conventions shared by every module of :mod:`lvla.scenes`:

* All coordinates are metres in the world frame, z up, the floor at ``z = 0``.
* The workspace (the room interior) is the box ``[0, W] x [0, D] x [0, H]``.
* Every region (obstacle, target, start region) is an axis-aligned box given as ``(lo, hi)`` corners
  with ``lo < hi`` componentwise.
* ``Warehouse.targets[i].target_id == i``: target ids are the positions in the tuple, ``0..n-1``.
  Target 0 is always the start pad (its box is the start region S, ``anchor == -1``).
"""

from __future__ import annotations

from dataclasses import dataclass, fields
from typing import Any

import numpy as np

Vec3 = tuple[float, float, float]
Box = tuple[Vec3, Vec3]  # (lo, hi), lo < hi componentwise

START_PAD_NAME = "the start pad"


def vec3(values: object) -> Vec3:
    """Three plain Python floats from any 3-sequence (numpy arrays included)."""
    x, y, z = (float(v) for v in values)  # type: ignore[union-attr]
    return (x, y, z)


def _check_box(what: str, lo: Vec3, hi: Vec3) -> None:
    if len(lo) != 3 or len(hi) != 3 or not all(a < b for a, b in zip(lo, hi, strict=True)):
        raise ValueError(f"{what}: need lo < hi componentwise, got lo={lo} hi={hi}")


@dataclass(frozen=True)
class SceneConfig:
    """Everything that shapes a randomized warehouse (lengths in metres, counts inclusive ranges).

    Built from the ``scenes`` params section by :meth:`from_params`; the schema (``lvla.config.ScenesParams``)
    checks the ranges.
    """

    workspace: Vec3  # room size W x D x H; the workspace box is [0,W]x[0,D]x[0,H]
    n_shelves: tuple[int, int]
    n_crates: tuple[int, int]
    n_pallets: tuple[int, int]
    n_tables: tuple[int, int]
    start_half: Vec3  # half-widths of the start region S; its bottom sits at z = clearance
    target_half: Vec3  # target box half-widths (a Mavic 2 Pro is ~0.32 x 0.24 x 0.08 m)
    clearance: float  # L-inf distance S and every target keep from every obstacle and from the walls
    grid_step: float  # resolution of the solvability grid
    max_resamples: int  # whole-layout redraws before giving up with a ValueError
    min_gap: float  # aisle: horizontal L-inf gap between any two obstacles, and from walls (shelves excepted)
    min_target_separation: float  # Euclidean distance between any two target centres (start pad included)
    n_targets: tuple[int, int]  # targets per env, start pad included; fewer than the low end -> redraw

    def __post_init__(self) -> None:
        for name in (
            "workspace",
            "n_shelves",
            "n_crates",
            "n_pallets",
            "n_tables",
            "start_half",
            "target_half",
            "n_targets",
        ):
            object.__setattr__(self, name, tuple(getattr(self, name)))  # lists from YAML become tuples

    @classmethod
    def from_params(cls, scenes: Any) -> SceneConfig:
        """From the ``scenes`` params section (``n_envs`` is the stage's count, not a warehouse's)."""
        return cls(**{f.name: getattr(scenes, f.name) for f in fields(cls)})


@dataclass(frozen=True)
class Obstacle:
    """A warehouse asset: one solid axis-aligned box standing on the floor."""

    name: str  # "red crate"; unique within a warehouse
    kind: str  # "shelf" | "crate" | "pallet" | "table"
    color: str  # palette colour name, "red"
    rgba: tuple[float, float, float, float]  # display colour, components in [0, 1]
    lo: Vec3
    hi: Vec3

    def __post_init__(self) -> None:
        _check_box(f"obstacle {self.name!r}", self.lo, self.hi)


@dataclass(frozen=True)
class Target:
    """A target region the drone must reach (box), named after the asset it is placed at."""

    target_id: int  # position in Warehouse.targets
    name: str  # "the top of the blue shelf", "the front of the red crate", "the start pad", ...
    anchor: int  # index into Warehouse.obstacles, -1 for the start pad
    lo: Vec3
    hi: Vec3

    def __post_init__(self) -> None:
        _check_box(f"target {self.target_id} {self.name!r}", self.lo, self.hi)

    @property
    def centre(self) -> np.ndarray:
        """Box centre, shape (3,), metres."""
        return (np.asarray(self.lo) + np.asarray(self.hi)) / 2


@dataclass(frozen=True)
class Warehouse:
    """One randomized environment: room, obstacles, start region S and named target boxes."""

    env_id: int
    workspace_lo: Vec3
    workspace_hi: Vec3
    obstacles: tuple[Obstacle, ...]
    start_lo: Vec3
    start_hi: Vec3
    targets: tuple[Target, ...]

    def __post_init__(self) -> None:
        _check_box("workspace", self.workspace_lo, self.workspace_hi)
        _check_box("start region", self.start_lo, self.start_hi)
        for i, target in enumerate(self.targets):
            if target.target_id != i:
                raise ValueError(f"targets[{i}] has target_id {target.target_id}; ids must equal positions")

    @property
    def obstacle_boxes(self) -> np.ndarray:
        """Obstacles as an array of shape (n, 2, 3): ``[:, 0]`` lo corners, ``[:, 1]`` hi corners, metres."""
        boxes = [(o.lo, o.hi) for o in self.obstacles]
        return np.asarray(boxes, dtype=float).reshape(len(boxes), 2, 3)

    @property
    def target_boxes(self) -> np.ndarray:
        """Target boxes, shape (n, 2, 3), row i is target id i."""
        boxes = [(t.lo, t.hi) for t in self.targets]
        return np.asarray(boxes, dtype=float).reshape(len(boxes), 2, 3)

    @property
    def target_centres(self) -> np.ndarray:
        """Target box centres, shape (n, 3), row i is target id i, metres."""
        return self.target_boxes.mean(axis=1)

    @property
    def start_box(self) -> np.ndarray:
        """The start region S, shape (2, 3)."""
        return np.asarray([self.start_lo, self.start_hi], dtype=float)

    @property
    def start_centre(self) -> np.ndarray:
        """Centre of the start region S, shape (3,), metres."""
        return self.start_box.mean(axis=0)

    @property
    def start_pad_id(self) -> int:
        """Target id of the start pad (the target whose box is S)."""
        return next(t.target_id for t in self.targets if t.anchor == -1)

    def target_names(self) -> list[str]:
        """Target names in id order."""
        return [t.name for t in self.targets]


@dataclass(frozen=True)
class Task:
    """A natural-language navigation task: visit ``target_ids`` in order, starting from S."""

    env_id: int
    task_id: int  # 0..5, equal to the family index (see lvla.scenes.tasks)
    family: str
    target_ids: tuple[int, ...]  # ordered
    instruction: str  # lower-case, no trailing period
