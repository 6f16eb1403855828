"""MuJoCo MJCF text for a warehouse: room, obstacles and (hidden, non-colliding) region boxes.

Model layout (all static geoms belong to the world body; lengths metres):

* ``floor``: a checkered plane at z = 0 over the workspace.
* ``wall_west`` (x < 0), ``wall_east`` (x > W), ``wall_south`` (y < 0), ``wall_north`` (y > D) and
  ``wall_ceiling`` (z > H): boxes ``WALL_THICKNESS`` thick whose inner faces lie exactly on the
  workspace boundary, so the interior ``[0,W]x[0,D]x[0,H]`` is free.
* ``obstacle_<i>``: ``Warehouse.obstacles[i]`` as a box geom in its colour.
* ``target_<id>`` and ``start_region``: semi-transparent boxes with ``contype=0 conaffinity=0`` in geom
  group ``REGION_GROUP`` (3), which MuJoCo does not render by default, so cameras do not see the goal;
  enable the group in ``MjvOption.geomgroup`` to draw them for debugging.

Rendering is sized for a CPU (Mesa llvmpipe): no shadow maps and no floor reflection, which cost
10x in frame rate at 64 px. Walls and ceiling are in geom group ``WALL_GROUP`` (2), so the room-view
camera, which sits outside the room, can hide them and look in like into a dollhouse.

Collisions: floor, walls and obstacles use ``contype=1 conaffinity=1`` (default classes ``static``),
so a drone geom with ``contype=1 conaffinity=1`` added later collides with all of them and with nothing
else. The hooks ``extra_assets`` (inserted at the end of ``<asset>``) and ``extra_worldbody`` (at the
end of ``<worldbody>``) are where the simulation stage adds the drone body, its collision geometry and
the onboard / room-view cameras. The text is deterministic: floats are rounded to 1e-9 m and written with ``repr``.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from xml.sax.saxutils import quoteattr

import numpy as np

from lvla.errors import ArtifactError
from lvla.scenes.model import Warehouse

WALL_THICKNESS = 0.1  # metres
REGION_GROUP = 3  # geom group of target / start boxes (hidden in default rendering)
WALL_GROUP = 2  # geom group of walls and ceiling (the room-view camera hides it)
FLOOR_RGB = ((0.42, 0.42, 0.45), (0.30, 0.30, 0.33))  # two mid greys, unlike any palette colour
TARGET_RGBA = (0.2, 0.9, 0.2, 0.3)
START_RGBA = (0.9, 0.9, 0.2, 0.3)
OFFSCREEN_SAMPLES = 0  # multisamples of the offscreen render buffer (see _header)


def _fmt(values: Iterable[float]) -> str:
    """Space-separated shortest reprs, rounded to 1 nm so that (lo + hi) / 2 prints without float noise."""
    return " ".join(repr(round(float(v), 9) + 0.0) for v in values)


def _box_geom(name: str, lo: np.ndarray, hi: np.ndarray, attrs: str) -> str:
    lo, hi = np.asarray(lo, dtype=float), np.asarray(hi, dtype=float)
    pos, size = (lo + hi) / 2, (hi - lo) / 2
    return f'    <geom name={quoteattr(name)} type="box" pos="{_fmt(pos)}" size="{_fmt(size)}" {attrs}/>'


def _walls(lo: np.ndarray, hi: np.ndarray) -> list[str]:
    """Four walls and the ceiling, inner faces on the workspace boundary, overlapping at the edges."""
    t = WALL_THICKNESS
    out_lo, out_hi = lo - t, hi + t
    faces = {
        "wall_west": (out_lo, [lo[0], out_hi[1], out_hi[2]]),
        "wall_east": ([hi[0], out_lo[1], out_lo[2]], out_hi),
        "wall_south": (out_lo, [out_hi[0], lo[1], out_hi[2]]),
        "wall_north": ([out_lo[0], hi[1], out_lo[2]], out_hi),
        "wall_ceiling": ([out_lo[0], out_lo[1], hi[2]], out_hi),
    }
    return [_box_geom(name, np.asarray(a), np.asarray(b), 'class="wall"') for name, (a, b) in faces.items()]


def _header(warehouse: Warehouse, extra_assets: str) -> list[str]:
    lo, hi = np.asarray(warehouse.workspace_lo), np.asarray(warehouse.workspace_hi)
    repeat = _fmt((hi[:2] - lo[:2]) / 2)  # one checker pair per 2 m: 1 m squares
    return [
        f'<mujoco model="warehouse_env_{warehouse.env_id}">',
        '  <compiler angle="radian"/>',
        '  <option timestep="0.01" gravity="0 0 -9.81"/>',
        "  <visual>",
        '    <headlight ambient="0.35 0.35 0.35" diffuse="0.4 0.4 0.4" specular="0.1 0.1 0.1"/>',
        # No multisampling of the offscreen buffer (MuJoCo's default is 4): on a CPU renderer it costs 2.7x in frame
        # rate, and the render stage and the closed loop both load this file, so training and evaluation see the
        # same (aliased) frames.
        f'    <quality offsamples="{OFFSCREEN_SAMPLES}"/>',
        "  </visual>",
        "  <default>",
        '    <default class="static">',
        '      <geom type="box" contype="1" conaffinity="1" friction="1 0.005 0.0001"/>',
        f'      <default class="wall"><geom rgba="0.78 0.78 0.74 1" group="{WALL_GROUP}"/></default>',
        '      <default class="obstacle"/>',
        "    </default>",
        '    <default class="region">',
        f'      <geom type="box" contype="0" conaffinity="0" group="{REGION_GROUP}" mass="0"/>',
        "    </default>",
        "  </default>",
        "  <asset>",
        f'    <texture name="floor_tex" type="2d" builtin="checker" rgb1="{_fmt(FLOOR_RGB[0])}" '
        f'rgb2="{_fmt(FLOOR_RGB[1])}" width="512" height="512"/>',
        f'    <material name="floor_mat" texture="floor_tex" texrepeat="{repeat}"/>',
        *([extra_assets] if extra_assets else []),
        "  </asset>",
    ]


def warehouse_mjcf(warehouse: Warehouse, extra_worldbody: str = "", extra_assets: str = "") -> str:
    """A complete MJCF model of ``warehouse``; ``extra_*`` are inserted verbatim (see the module docstring)."""
    lo, hi = np.asarray(warehouse.workspace_lo), np.asarray(warehouse.workspace_hi)
    centre, half = (lo + hi) / 2, (hi - lo) / 2
    light_z = hi[2] - 0.05
    body = [
        f'    <light name="light_0" pos="{_fmt([lo[0] + half[0] / 2, centre[1], light_z])}" dir="0 0 -1" '
        'diffuse="0.5 0.5 0.5" castshadow="false"/>',
        f'    <light name="light_1" pos="{_fmt([hi[0] - half[0] / 2, centre[1], light_z])}" dir="0 0 -1" '
        'diffuse="0.5 0.5 0.5" castshadow="false"/>',
        f'    <geom name="floor" type="plane" pos="{_fmt([centre[0], centre[1], lo[2]])}" '
        f'size="{_fmt([half[0], half[1], 0.1])}" material="floor_mat" class="static"/>',
        *_walls(lo, hi),
    ]
    for i, o in enumerate(warehouse.obstacles):
        body.append(_box_geom(f"obstacle_{i}", o.lo, o.hi, f'class="obstacle" rgba="{_fmt(o.rgba)}"'))
    for t in warehouse.targets:
        body.append(_box_geom(f"target_{t.target_id}", t.lo, t.hi, f'class="region" rgba="{_fmt(TARGET_RGBA)}"'))
    start_attrs = f'class="region" rgba="{_fmt(START_RGBA)}"'
    body.append(_box_geom("start_region", warehouse.start_lo, warehouse.start_hi, start_attrs))
    if extra_worldbody:
        body.append(extra_worldbody)
    lines = [*_header(warehouse, extra_assets), "  <worldbody>", *body, "  </worldbody>", "</mujoco>"]
    return "\n".join(lines) + "\n"


def mjcf_path(folder: Path, env_id: int) -> Path:
    """Where stage ``scenes`` writes warehouse ``env_id``'s complete model (drone and cameras included)."""
    return Path(folder) / f"env_{int(env_id):02d}.xml"


def read_mjcf(folder: Path, env_id: int) -> str:
    """The complete MJCF text of warehouse ``env_id`` from stage ``scenes``."""
    path = mjcf_path(folder, env_id)
    if not path.is_file():
        raise ArtifactError(f"missing artifact {path}: it is written by stage 'scenes'; run `dvc repro scenes`")
    return path.read_text()
