"""Headless rendering of the egocentric and room-view cameras.

The backend comes from ``MUJOCO_GL`` (default ``egl``; ``osmesa`` is the software fallback), read by
MuJoCo when it is first imported, so this module sets the default before importing it. Frames are
uint8 RGB, (H, W, 3). Rendering is deterministic: the same model and pose give the same pixels.
"""

from __future__ import annotations

import os

os.environ.setdefault("MUJOCO_GL", "egl")

import mujoco  # noqa: E402
import numpy as np  # noqa: E402

from lvla.scenes.mjcf import WALL_GROUP  # noqa: E402
from lvla.sim.model import DRONE_GROUP, yaw_quaternion  # noqa: E402

CAMERAS = ("ego", "room")


def drone_qpos_address(model: mujoco.MjModel) -> int:
    """Index of the drone free joint's first qpos entry (x, y, z, qw, qx, qy, qz follow)."""
    joint = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_JOINT, "drone_joint")
    if joint < 0:
        raise ValueError("the model has no drone_joint: build it with lvla.sim.model.complete_mjcf")
    return int(model.jnt_qposadr[joint])


def set_pose(model: mujoco.MjModel, data: mujoco.MjData, position: np.ndarray, yaw: float) -> None:
    """Place the (level) drone at ``position`` with heading ``yaw`` and zero velocity."""
    adr = drone_qpos_address(model)
    data.qpos[adr : adr + 3] = position
    data.qpos[adr + 3 : adr + 7] = yaw_quaternion(yaw)
    data.qvel[:] = 0.0


def _options() -> dict[str, mujoco.MjvOption]:
    """Per camera: the ego view hides the drone itself, the room view hides walls and ceiling."""
    out = {}
    for camera, hidden in (("ego", DRONE_GROUP), ("room", WALL_GROUP)):
        option = mujoco.MjvOption()
        option.geomgroup[hidden] = 0
        out[camera] = option
    return out


class SceneRenderer:
    """Renders both cameras of one warehouse model at a square resolution. Close it (or use ``with``)."""

    def __init__(self, xml: str, resolution: int) -> None:
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        self.renderer = mujoco.Renderer(self.model, resolution, resolution)
        self.options = _options()
        self.resolution = resolution

    def render(self, states: np.ndarray) -> dict[str, np.ndarray]:
        """Frames for poses ``states`` (K, 4) = (x, y, z, yaw): camera -> uint8 (K, H, W, 3)."""
        out = {c: np.empty((len(states), self.resolution, self.resolution, 3), dtype=np.uint8) for c in CAMERAS}
        for k, state in enumerate(np.asarray(states, dtype=float)):
            set_pose(self.model, self.data, state[:3], state[3])
            mujoco.mj_kinematics(self.model, self.data)
            mujoco.mj_camlight(self.model, self.data)
            for camera in CAMERAS:
                self.renderer.update_scene(self.data, camera=camera, scene_option=self.options[camera])
                out[camera][k] = self.renderer.render()
        return out

    def close(self) -> None:
        self.renderer.close()

    def __enter__(self) -> SceneRenderer:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
