"""The batched closed-loop simulator: many rollouts in one warehouse advance together.

``reset(s0s, seeds)`` places B drones; ``observe()`` returns both cameras' frames and the states;
``execute(action_chunks)`` applies K absolute-position actions per rollout at ``rate_hz``.

Tracking modes:
* ``kinematic`` (the paper's position updates): each step moves the drone towards the commanded
  position, at most v_max / rate_hz per axis (the velocity limit);
* ``dynamic``: a free body under gravity driven by a PD force towards the setpoint,
  F = m (k_p (a - p) - k_d v) + m g, limited to a thrust of ``thrust_to_weight`` m g with F_z >= 0,
  integrated by MuJoCo at ``physics_dt``, its velocity clipped to v_max per axis. Attitude is not
  simulated: the drone stays level and its yaw follows the heading rule, as in kinematic mode.

In both modes the exogenous disturbance w_t ~ N(0, σ_w² I) is added to the position after every
control step (a gust), drawn from each rollout's own seeded stream, so a batch gives exactly what
its rollouts give one by one. The heading and the velocity a policy observes follow the commanded
positions (the controller's own set-points), as in the rendered demonstrations, whose samples are
the commands: a gust neither turns the drone nor shows up as motion. Collisions (any contact of the
drone's collision cylinder with the floor, a wall or an obstacle) are detected by MuJoCo's collision
pass, in kinematic mode at sub-steps of at most ``max_substep`` metres so a fast step cannot jump
through a thin box.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from lvla.sim.model import DRONE_MASS, initial_heading, next_heading
from lvla.sim.render import SceneRenderer, mujoco, set_pose

GRAVITY = 9.81


@dataclass(frozen=True)
class SimConfig:
    """Closed-loop simulation parameters (SI units)."""

    mode: str  # kinematic | dynamic
    rate_hz: float
    sigma_w: float  # m: disturbance standard deviation per step and axis
    v_max: float  # m/s per axis
    kp: float  # 1/s² (dynamic): critically damped at 8 rad/s with kd = 16
    kd: float  # 1/s (dynamic)
    thrust_to_weight: float  # (dynamic)
    physics_dt: float  # s (dynamic)
    heading_smoothing: float
    max_substep: float  # m (kinematic collision checks)

    @classmethod
    def from_params(cls, sim: Any, rate_hz: float) -> SimConfig:
        """From the ``sim`` params section and the control rate."""
        return cls(rate_hz=rate_hz, **{f.name: getattr(sim, f.name) for f in fields(cls) if f.name != "rate_hz"})


class BatchSimulator:
    """B rollouts of one warehouse model; states are (x, y, z, yaw)."""

    def __init__(self, xml: str, settings: SimConfig, resolution: int | None = None) -> None:
        if settings.mode not in ("kinematic", "dynamic"):
            raise ValueError(f"unknown tracking mode {settings.mode!r}; choose 'kinematic' or 'dynamic'")
        self.s = settings
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.model.opt.timestep = settings.physics_dt
        self.drone_geom = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, "drone_collision")
        self.drone_body = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_BODY, "drone")
        self.renderer = SceneRenderer(xml, resolution) if resolution else None
        floor = mujoco.mj_name2id(self.model, mujoco.mjtObj.mjOBJ_GEOM, "floor")
        self.centre = self.model.geom_pos[floor].copy()  # the floor plane is centred on the room
        self.datas: list[mujoco.MjData] = []

    def reset(self, starts: np.ndarray, seeds: Sequence[int]) -> None:
        """Place one drone per start (B, 3), level, facing the room centre; one disturbance stream per seed."""
        starts = np.asarray(starts, dtype=float)
        if len(seeds) != len(starts):
            raise ValueError(f"one seed per rollout: {len(starts)} starts but {len(seeds)} seeds")
        centre = self.centre
        self.rngs = [np.random.default_rng(seed) for seed in seeds]
        self.datas = [mujoco.MjData(self.model) for _ in starts]
        self.positions = [[p.copy()] for p in starts]
        self.commands = [[p.copy()] for p in starts]  # the start, then every commanded position
        self.yaws = [[initial_heading(p, centre)] for p in starts]
        self.collisions: list[list[bool]] = [[] for _ in starts]
        for data, p, yaw in zip(self.datas, starts, self.yaws, strict=True):
            set_pose(self.model, data, p, yaw[0])
            mujoco.mj_fwdPosition(self.model, data)

    @property
    def states(self) -> np.ndarray:
        """Current (B, 4) states."""
        return np.array([[*p[-1], y[-1]] for p, y in zip(self.positions, self.yaws, strict=True)])

    @property
    def velocities(self) -> np.ndarray:
        """(B, 3) commanded velocity over the last step, (c_t − c_{t−1})·rate (zero before the first step).

        The controller knows its own set-points, so this is free of the disturbance; for a demonstration
        (whose samples are the commands) it is the backward difference of its positions, as in training.
        """
        return np.array([(c[-1] - c[-2]) * self.s.rate_hz if len(c) > 1 else np.zeros(3) for c in self.commands])

    def observe(self) -> dict[str, np.ndarray]:
        """{"ego": (B, H, W, 3), "room": (B, H, W, 3), "state": (B, 4)} (frames only with a resolution)."""
        states = self.states
        frames = self.renderer.render(states) if self.renderer else {}
        return {**frames, "state": states}

    def execute(self, action_chunks: np.ndarray) -> np.ndarray:
        """Apply (B, K, 3) absolute-position actions; returns (B, K) collision flags of these steps."""
        chunks = np.asarray(action_chunks, dtype=float)
        if chunks.ndim != 3 or chunks.shape[0] != len(self.datas) or chunks.shape[2] != 3:
            raise ValueError(f"action chunks must have shape ({len(self.datas)}, K, 3), got {chunks.shape}")
        flags = np.zeros(chunks.shape[:2], dtype=bool)
        for b, chunk in enumerate(chunks):
            for k, target in enumerate(chunk):
                flags[b, k] = self._step(b, target)
        return flags

    def _step(self, b: int, target: np.ndarray) -> bool:
        data, rng = self.datas[b], self.rngs[b]
        before = self.positions[b][-1]
        collided = self._kinematic(data, before, target) if self.s.mode == "kinematic" else self._dynamic(data, target)
        after = self._position(data)
        if self.s.sigma_w > 0:
            after = after + rng.normal(0.0, self.s.sigma_w, size=3)
        # The heading follows the commanded travel, not the disturbance: a hovering drone keeps its heading.
        commanded = np.asarray(target, dtype=float) - self.commands[b][-1]
        yaw = float(next_heading(self.yaws[b][-1], commanded, self.s.heading_smoothing))
        self._place(data, after, yaw)
        mujoco.mj_fwdPosition(self.model, data)
        collided |= self._in_contact(data)
        self.commands[b].append(np.asarray(target, dtype=float).copy())
        self.positions[b].append(after)
        self.yaws[b].append(yaw)
        self.collisions[b].append(bool(collided))
        return bool(collided)

    def _kinematic(self, data: mujoco.MjData, before: np.ndarray, target: np.ndarray) -> bool:
        limit = self.s.v_max / self.s.rate_hz
        after = before + np.clip(target - before, -limit, limit)
        n = max(1, math.ceil(np.abs(after - before).max() / self.s.max_substep))
        collided = False
        for j in range(1, n + 1):  # sub-steps along the move: no tunnelling through thin boxes
            set_pose(self.model, data, before + (after - before) * j / n, self._yaw(data))
            mujoco.mj_fwdPosition(self.model, data)
            collided |= self._in_contact(data)
        return collided

    def _dynamic(self, data: mujoco.MjData, target: np.ndarray) -> bool:
        m, g = DRONE_MASS, GRAVITY
        collided = False
        for _ in range(max(1, round(1.0 / (self.s.rate_hz * self.s.physics_dt)))):
            p, v = data.qpos[0:3], data.qvel[0:3]  # the drone's free joint is the model's only joint
            force = m * (self.s.kp * (target - p) - self.s.kd * v) + np.array([0.0, 0.0, m * g])
            force[2] = max(force[2], 0.0)  # rotors push, never pull
            norm, cap = np.linalg.norm(force), self.s.thrust_to_weight * m * g
            data.xfrc_applied[self.drone_body, :3] = force * min(1.0, cap / norm) if norm > 0 else force
            mujoco.mj_step(self.model, data)
            data.qvel[0:3] = np.clip(data.qvel[0:3], -self.s.v_max, self.s.v_max)
            data.qvel[3:6] = 0.0  # level flight: no attitude dynamics
            collided |= self._in_contact(data)
        return collided

    def _place(self, data: mujoco.MjData, position: np.ndarray, yaw: float) -> None:
        """Move the body to ``position`` with heading ``yaw``, keeping its linear velocity (dynamic mode)."""
        velocity = data.qvel[0:3].copy()
        set_pose(self.model, data, position, yaw)
        data.qvel[0:3] = velocity

    @staticmethod
    def _yaw(data: mujoco.MjData) -> float:
        w, z = data.qpos[3], data.qpos[6]
        return 2.0 * math.atan2(z, w)

    @staticmethod
    def _position(data: mujoco.MjData) -> np.ndarray:
        return data.qpos[0:3].copy()

    def _in_contact(self, data: mujoco.MjData) -> bool:
        contacts = data.contact[: data.ncon]
        return bool(np.any((contacts.geom1 == self.drone_geom) | (contacts.geom2 == self.drone_geom)))

    def trajectory(self) -> np.ndarray:
        """(B, t+1, 3) positions s_0..s_t of every rollout."""
        return np.array([np.stack(p) for p in self.positions])

    def close(self) -> None:
        if self.renderer:
            self.renderer.close()
