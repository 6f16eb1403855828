"""The simulated scene: a warehouse MJCF completed with a Mavic-sized drone and two cameras.

Drone (DJI Mavic 2 Pro, unfolded ≈ 0.32 x 0.24 x 0.08 m, 0.907 kg): a free body with a dark box
fuselage, four arms and four rotor discs (visual only, geom group 1), and one collision geometry,
a vertical cylinder of radius 0.2 m and half-height 0.06 m (group 4, never drawn). A cylinder is
invariant under the drone's yaw, and it fits inside CRATE's corridor clearance δ = 0.27 m, so a
certified trajectory flown exactly cannot touch an obstacle.

Cameras:
* ``ego``: on the drone's nose, looking along the drone's heading and 15° down, fovy 90°. The
  drone only yaws (it stays level); its heading follows the direction of horizontal travel,
  smoothed (:func:`heading_sequence`). The drone's own visual geoms are hidden in this view.
* ``room``: fixed, above and in front of the room's south side, looking down at the floor,
  fovy 75°; walls and ceiling (geom group 2) are hidden in this view so it sees the whole room,
  and a magenta beacon sphere on the drone (hidden in the ego view) marks where the drone is.
"""

from __future__ import annotations

import math

import numpy as np

from lvla.scenes.mjcf import warehouse_mjcf
from lvla.scenes.model import Warehouse

DRONE_MASS = 0.907  # kg
COLLISION_RADIUS = 0.2  # m
COLLISION_HALF_HEIGHT = 0.06  # m
DRONE_GROUP = 1  # visual geoms of the drone (hidden in the egocentric view)
COLLISION_GROUP = 4  # never rendered
EGO_FOVY, ROOM_FOVY = 90.0, 75.0  # degrees
EGO_PITCH = math.radians(15.0)  # camera tilt below the horizon
BEACON_RADIUS = 0.18  # m: the magenta sphere that marks the drone in the room view


def _f(values: np.ndarray | list[float]) -> str:
    return " ".join(repr(round(float(v), 6) + 0.0) for v in values)


def drone_xml() -> str:
    """The drone body with its free joint, visual geoms, collision cylinder and egocentric camera."""
    visual = f'group="{DRONE_GROUP}" contype="0" conaffinity="0" density="0"'
    arms, rotors = [], []
    for i, (sx, sy) in enumerate(((1, 1), (1, -1), (-1, 1), (-1, -1))):
        tip = _f([0.13 * sx, 0.11 * sy, 0.01])
        arms.append(
            f'      <geom name="drone_arm_{i}" type="capsule" fromto="0 0 0 {tip}" size="0.012" '
            f'rgba="0.2 0.2 0.22 1" {visual}/>'
        )
        rotors.append(
            f'      <geom name="drone_rotor_{i}" type="cylinder" pos="{tip}" size="0.065 0.004" '
            f'rgba="0.75 0.75 0.78 0.8" {visual}/>'
        )
    up = [math.sin(EGO_PITCH), 0.0, math.cos(EGO_PITCH)]  # camera y axis; it looks along -z = forward, down
    return "\n".join(
        [
            '    <body name="drone" pos="0 0 1">',
            '      <freejoint name="drone_joint"/>',
            f'      <geom name="drone_collision" type="cylinder" size="{COLLISION_RADIUS} {COLLISION_HALF_HEIGHT}" '
            f'mass="{DRONE_MASS}" group="{COLLISION_GROUP}" contype="2" conaffinity="1" rgba="1 0 0 0.3"/>',
            f'      <geom name="drone_fuselage" type="box" size="0.1 0.045 0.035" rgba="0.28 0.28 0.3 1" {visual}/>',
            *arms,
            *rotors,
            # A beacon the room view can see: at 64 px the room spans ~12 m, so the Mavic itself is
            # under a pixel; the ego view hides it with the rest of the drone.
            f'      <geom name="drone_beacon" type="sphere" pos="0 0 0.05" size="{BEACON_RADIUS}" '
            f'rgba="1 0.2 0.8 1" {visual}/>',
            f'      <camera name="ego" pos="0.14 0 0" xyaxes="0 -1 0 {_f(up)}" fovy="{EGO_FOVY}"/>',
            "    </body>",
        ]
    )


def room_camera_xml(lo: np.ndarray, hi: np.ndarray) -> str:
    """The fixed room-view camera for the workspace box [lo, hi]."""
    size = hi - lo
    pos = np.array([lo[0] + size[0] / 2, lo[1] - 0.1 * size[1], lo[2] + 1.9 * size[2]])
    look = np.array([lo[0] + size[0] / 2, lo[1] + 0.5 * size[1], lo[2]])
    forward = (look - pos) / np.linalg.norm(look - pos)
    right = np.cross(forward, [0.0, 0.0, 1.0])
    right /= np.linalg.norm(right)
    up = np.cross(right, forward)
    return f'    <camera name="room" pos="{_f(pos)}" xyaxes="{_f(right)} {_f(up)}" fovy="{ROOM_FOVY}"/>'


def complete_mjcf(warehouse: Warehouse) -> str:
    """The warehouse model with the drone and both cameras: what the renderer and simulator load."""
    lo, hi = np.asarray(warehouse.workspace_lo, dtype=float), np.asarray(warehouse.workspace_hi, dtype=float)
    return warehouse_mjcf(warehouse, extra_worldbody=room_camera_xml(lo, hi) + "\n" + drone_xml())


def wrap(angle: np.ndarray | float) -> np.ndarray:
    """Angles wrapped to (-π, π]."""
    return np.pi - np.mod(np.pi - np.asarray(angle), 2 * np.pi)


def initial_heading(start: np.ndarray, workspace_centre: np.ndarray) -> float:
    """Yaw at t = 0: facing the room centre, so the first frames show the room."""
    d = np.asarray(workspace_centre) - np.asarray(start)
    return float(math.atan2(d[1], d[0]))


def next_heading(yaw: np.ndarray, step: np.ndarray, smoothing: float, min_step: float = 1e-3) -> np.ndarray:
    """Heading after a displacement ``step`` (..., 3): turn a fraction ``smoothing`` towards the travel direction.

    Below ``min_step`` metres of horizontal motion the heading is held (hovering does not spin).
    """
    moving = np.hypot(step[..., 0], step[..., 1]) >= min_step
    target = np.arctan2(step[..., 1], step[..., 0])
    return np.where(moving, wrap(yaw + smoothing * wrap(target - yaw)), yaw)


def heading_sequence(positions: np.ndarray, yaw0: float, smoothing: float) -> np.ndarray:
    """Yaw at every sample of a (T, 3) trajectory, by :func:`next_heading` from ``yaw0``."""
    yaws = np.empty(len(positions))
    yaws[0] = yaw0
    for t in range(1, len(positions)):
        yaws[t] = next_heading(yaws[t - 1], positions[t] - positions[t - 1], smoothing)
    return yaws


def yaw_quaternion(yaw: np.ndarray | float) -> np.ndarray:
    """(w, x, y, z) of a rotation by ``yaw`` about z; shape (..., 4)."""
    half = np.asarray(yaw) / 2
    return np.stack([np.cos(half), np.zeros_like(half), np.zeros_like(half), np.sin(half)], axis=-1)
