"""Rendered observations of the CRATE demonstrations (stage ``render``).

A demonstration is observed over the whole evaluation episode: its flight, then the hover phase in
which it holds its final rest state (as the monitor's episodes and closed-loop rollouts do), so every
query of a rollout has training counterparts. Both cameras are rendered at the decision points 0,
stride, 2·stride, ... of the flight and every ``hover_stride`` steps of the hover (near-identical
frames, so fewer of them). The state is what a rollout observes: the heading of
:func:`lvla.sim.model.heading_sequence` and the backward-difference velocity of the positions, which
are the demonstration's commands (:attr:`lvla.sim.simulator.BatchSimulator.velocities`). Frames are a
pure function of (trajectory, model and the render settings): the same pixels whatever the worker
count. Trajectories are split into shards of consecutive ids, one Parquet file each.
"""

from __future__ import annotations

import hashlib
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from lvla.artifacts import write_parquet
from lvla.sim.episode import held
from lvla.sim.model import heading_sequence, initial_heading
from lvla.sim.render import CAMERAS, SceneRenderer
from lvla.sim.tables import frames_schema, frames_table, shard_path


@dataclass(frozen=True)
class RenderConfig:
    """What the frames of a demonstration are."""

    resolution: int  # px, square
    stride: int  # decision steps of the flight
    hover_stride: int  # decision steps of the hover phase
    episode_steps: int  # samples of an episode: the flight, then its final state held
    smoothing: float  # the heading rule's fraction per step
    rate_hz: float
    shard_size: int  # trajectories per output file

    @classmethod
    def from_params(cls, params: Any) -> RenderConfig:
        """From the ``render`` section, ``monitor.episode_steps`` (the episode), ``sim.heading_smoothing`` and
        ``rate_hz``."""
        r = params.render
        return cls(
            r.resolution,
            r.stride,
            r.hover_stride,
            params.monitor.episode_steps,
            params.sim.heading_smoothing,
            params.rate_hz,
            r.shard_size,
        )


@dataclass(frozen=True)
class Shard:
    """One fan-out task: consecutive trajectories, rendered into one file."""

    index: int
    path: Path
    traj_ids: tuple[int, ...]
    env_ids: tuple[int, ...]
    positions: tuple[np.ndarray, ...]  # (n_i, 3) each
    models: dict[int, str]  # env id -> complete MJCF text
    cfg: RenderConfig


def make_shards(
    folder: Path,
    traj_ids: Sequence[int],
    env_ids: Sequence[int],
    positions: Sequence[np.ndarray],
    models: dict[int, str],
    cfg: RenderConfig,
) -> list[Shard]:
    """The trajectories cut into shards of ``cfg.shard_size`` consecutive ones, each with the models it needs."""
    shards = []
    for index, first in enumerate(range(0, len(traj_ids), cfg.shard_size)):
        part = slice(first, first + cfg.shard_size)
        envs = tuple(env_ids[part])
        shards.append(
            Shard(
                index,
                shard_path(folder, index),
                tuple(traj_ids[part]),
                envs,
                tuple(positions[part]),
                {e: models[e] for e in set(envs)},
                cfg,
            )
        )
    return shards


def decision_steps(n_samples: int, stride: int, episode_steps: int, hover_stride: int) -> np.ndarray:
    """Steps with frames: 0, stride, ... over the flight (< n_samples), then every ``hover_stride`` steps of the
    hover phase, counted from the flight's end, up to the episode's last sample."""
    flight = np.arange(0, n_samples, stride)
    hover = np.arange(n_samples - 1 + hover_stride, episode_steps, hover_stride)
    return np.concatenate([flight, hover])


def trajectory_states(positions: np.ndarray, centre: np.ndarray, smoothing: float, rate_hz: float) -> np.ndarray:
    """(n, 7) states (x, y, z, yaw, vx, vy, vz): the heading rule along the trajectory and the backward-difference
    velocity (p_t − p_{t−1})·rate, zero at t = 0 (what :class:`lvla.sim.simulator.BatchSimulator` reports)."""
    yaw = heading_sequence(positions, initial_heading(positions[0], centre), smoothing)
    velocity = np.vstack([np.zeros((1, 3)), np.diff(positions, axis=0) * rate_hz])
    return np.column_stack([positions, yaw, velocity])


_RENDERERS: dict[str, SceneRenderer] = {}  # per worker process: one renderer per model, reused by its shards


def _renderer(xml: str, resolution: int) -> SceneRenderer:
    key = hashlib.sha256(f"{resolution}\n{xml}".encode()).hexdigest()
    if key not in _RENDERERS:
        _RENDERERS[key] = SceneRenderer(xml, resolution)
    return _RENDERERS[key]


def render_shard(shard: Shard) -> int:
    """Render one shard and write its file atomically; returns the number of rows."""
    ids, steps, cameras, images, states = [], [], [], [], []
    for traj_id, env_id, pos in zip(shard.traj_ids, shard.env_ids, shard.positions, strict=True):
        c = shard.cfg
        renderer = _renderer(shard.models[env_id], c.resolution)
        centre = renderer.model.geom_pos[renderer.model.geom("floor").id]
        full = trajectory_states(held(pos, c.episode_steps), centre, c.smoothing, c.rate_hz)
        picked = decision_steps(len(pos), c.stride, c.episode_steps, c.hover_stride)
        frames = renderer.render(full[picked, :4])
        for k, step in enumerate(picked):
            for camera in CAMERAS:
                ids.append(traj_id)
                steps.append(int(step))
                cameras.append(camera)
                images.append(frames[camera][k].ravel())
                states.append(full[step])
    table = frames_table(ids, steps, cameras, images, states, shard.cfg.resolution)
    write_parquet(table, shard.path, frames_schema(shard.cfg.resolution))
    return table.num_rows
