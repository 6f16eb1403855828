"""Rendered observations of the CRATE demonstrations (stage ``render``).

Both cameras are rendered at the decision points 0, stride, 2·stride, ... of every trajectory (the
policy is queried every ``eval.actions_per_query`` steps in closed loop; training samples windows
from more start times, so the stride is a parameter). The drone's heading at each sample follows
:func:`lvla.sim.model.heading_sequence` from the trajectory itself, so frames are a pure function
of (trajectory, model, resolution, stride, smoothing): the same pixels whatever the worker count.
Trajectories are split into shards of consecutive ids, one Parquet file each.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from lvla.artifacts import write_parquet
from lvla.sim.model import heading_sequence, initial_heading
from lvla.sim.render import CAMERAS, SceneRenderer
from lvla.sim.tables import frames_schema, frames_table


@dataclass(frozen=True)
class Shard:
    """One fan-out task: consecutive trajectories, rendered into one file."""

    index: int
    path: Path
    traj_ids: tuple[int, ...]
    env_ids: tuple[int, ...]
    positions: tuple[np.ndarray, ...]  # (n_i, 3) each
    velocities: tuple[np.ndarray, ...]
    models: dict[int, str]  # env id -> complete MJCF text
    resolution: int
    stride: int
    smoothing: float


def decision_steps(n_samples: int, stride: int) -> np.ndarray:
    """Sample indices at which the policy is queried: 0, stride, ... (< n_samples)."""
    return np.arange(0, n_samples, stride)


def trajectory_states(
    positions: np.ndarray, velocities: np.ndarray, centre: np.ndarray, smoothing: float
) -> np.ndarray:
    """(n, 7) states (x, y, z, yaw, vx, vy, vz) with the heading rule applied along the trajectory."""
    yaw = heading_sequence(positions, initial_heading(positions[0], centre), smoothing)
    return np.column_stack([positions, yaw, velocities])


_RENDERERS: dict[str, SceneRenderer] = {}  # per worker process: one renderer per model, reused by its shards


def _renderer(xml: str, resolution: int) -> SceneRenderer:
    key = hashlib.sha256(f"{resolution}\n{xml}".encode()).hexdigest()
    if key not in _RENDERERS:
        _RENDERERS[key] = SceneRenderer(xml, resolution)
    return _RENDERERS[key]


def render_shard(shard: Shard) -> int:
    """Render one shard and write its file atomically; returns the number of rows."""
    ids, steps, cameras, images, states = [], [], [], [], []
    for traj_id, env_id, pos, vel in zip(shard.traj_ids, shard.env_ids, shard.positions, shard.velocities, strict=True):
        renderer = _renderer(shard.models[env_id], shard.resolution)
        centre = renderer.model.geom_pos[renderer.model.geom("floor").id]
        full = trajectory_states(pos, vel, centre, shard.smoothing)
        picked = decision_steps(len(pos), shard.stride)
        frames = renderer.render(full[picked, :4])
        for k, step in enumerate(picked):
            for camera in CAMERAS:
                ids.append(traj_id)
                steps.append(int(step))
                cameras.append(camera)
                images.append(frames[camera][k].ravel())
                states.append(full[step])
    table = frames_table(ids, steps, cameras, images, states, shard.resolution)
    write_parquet(table, shard.path, frames_schema(shard.resolution))
    return table.num_rows
