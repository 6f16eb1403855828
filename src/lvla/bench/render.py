"""`lvla bench render`: camera frame rates, render-stage scaling over workers, closed-loop steps per second."""

from __future__ import annotations

import tempfile
import time
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

import numpy as np

from lvla.parallel import fan_out
from lvla.sim.frames import Shard, render_shard
from lvla.sim.render import CAMERAS, SceneRenderer, mujoco, set_pose
from lvla.sim.simulator import BatchSimulator, SimConfig

TARGET_SCALING = 1.7


def camera_fps(xml: str, resolution: int, frames: int = 300) -> dict[str, float]:
    """Frames per second of each camera alone, one process, along a line through the room."""
    out = {}
    with SceneRenderer(xml, resolution) as r:
        poses = np.column_stack(
            [np.linspace(1, 9, frames), np.full(frames, 4.0), np.full(frames, 1.5), np.zeros(frames)]
        )
        for camera in CAMERAS:
            start = time.perf_counter()
            for pose in poses:
                set_pose(r.model, r.data, pose[:3], pose[3])
                mujoco.mj_kinematics(r.model, r.data)
                mujoco.mj_camlight(r.model, r.data)
                r.renderer.update_scene(r.data, camera=camera, scene_option=r.options[camera])
                r.renderer.render()
            out[camera] = frames / (time.perf_counter() - start)
    return out


def stage_throughput(shards: Sequence[Shard], workers: int, runner: str = "processes") -> tuple[float, int]:
    """(frames per second, frames) of rendering ``shards`` through the fan-out, into a scratch folder."""
    with tempfile.TemporaryDirectory(prefix="lvla-bench-render-") as tmp:
        moved = [replace(s, path=Path(tmp) / s.path.name) for s in shards]
        start = time.perf_counter()
        rows = sum(fan_out(render_shard, moved, runner=runner, workers=workers, desc=f"render x{workers}"))
        return rows / (time.perf_counter() - start), rows


def closed_loop_steps(
    xml: str, starts: np.ndarray, sim_config: SimConfig, resolution: int, queries: int = 3, chunk: int = 40
) -> float:
    """Simulator steps per second for len(starts) rollouts, rendering both cameras at every query."""
    sim = BatchSimulator(xml, sim_config, resolution=resolution)
    sim.reset(starts, seeds=list(range(len(starts))))
    rng = np.random.default_rng(0)
    start = time.perf_counter()
    for _ in range(queries):
        states = sim.observe()["state"]
        drift = rng.normal(scale=0.02, size=(len(starts), chunk, 3)).cumsum(axis=1)
        sim.execute(states[:, None, :3] + drift)  # a slow random walk from wherever each drone is
    seconds = time.perf_counter() - start
    sim.close()
    return len(starts) * queries * chunk / seconds
