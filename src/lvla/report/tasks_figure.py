"""The six-task figure (the paper's Figure 2 analogue): one warehouse, several demonstrations per task.

Six top views (x right, y up, metres), one per task: the obstacles in their colours, the start
region, the task's targets numbered in visiting order, and up to ``per_task`` CRATE trajectories.
Beside them, a room-view frame of the same warehouse rendered at a readable size.
:func:`warehouse_tasks_figure` builds it from the scenes and crate tables (the report stage and
``lvla figure tasks`` both use it).
"""

from __future__ import annotations

import textwrap
from collections.abc import Iterable, Sequence
from pathlib import Path

import numpy as np
import pyarrow as pa
from matplotlib.patches import Rectangle

from lvla.report.plotting import plt, save_png
from lvla.scenes.model import Task, Warehouse


def top_view(ax: plt.Axes, warehouse: Warehouse, task: Task, paths: Sequence[np.ndarray]) -> None:
    lo, hi = warehouse.workspace_lo, warehouse.workspace_hi
    ax.add_patch(Rectangle(lo[:2], hi[0] - lo[0], hi[1] - lo[1], fill=False, lw=1.5, ec="0.3"))
    for o in warehouse.obstacles:
        ax.add_patch(Rectangle(o.lo[:2], o.hi[0] - o.lo[0], o.hi[1] - o.lo[1], fc=o.rgba[:3], ec="0.2", lw=0.5))
    s_lo, s_hi = warehouse.start_lo, warehouse.start_hi
    ax.add_patch(Rectangle(s_lo[:2], s_hi[0] - s_lo[0], s_hi[1] - s_lo[1], fc="none", ec="k", lw=1.2, ls=":"))
    for order, target_id in enumerate(task.target_ids, start=1):
        t = warehouse.targets[target_id]
        ax.add_patch(
            Rectangle(t.lo[:2], t.hi[0] - t.lo[0], t.hi[1] - t.lo[1], fc=(0.2, 0.8, 0.2, 0.25), ec="g", lw=1.2)
        )
        ax.annotate(str(order), t.centre[:2] + [0.35, 0.35], color="darkgreen", fontsize=9, weight="bold")
    for path in paths:
        ax.plot(path[:, 0], path[:, 1], lw=1.0, alpha=0.8)
        ax.plot(*path[0, :2], "k.", ms=4)
    ax.set_xlim(lo[0] - 0.2, hi[0] + 0.2)
    ax.set_ylim(lo[1] - 0.2, hi[1] + 0.2)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_title(f"{task.task_id} {task.family}\n" + "\n".join(textwrap.wrap(task.instruction, 38)), fontsize=7)


def tasks_figure(
    warehouse: Warehouse,
    tasks: Sequence,
    paths_by_task: dict[int, list[np.ndarray]],
    room_frame: np.ndarray,
    path: Path,
    per_task: int = 5,
) -> Path:
    """Write the figure to ``path`` (PNG) atomically and return it."""
    fig = plt.figure(figsize=(13, 7.4), dpi=130)
    grid = fig.add_gridspec(2, 4, width_ratios=[1, 1, 1, 1.25])
    for i, task in enumerate(tasks[:6]):
        top_view(fig.add_subplot(grid[i // 3, i % 3]), warehouse, task, paths_by_task.get(task.task_id, [])[:per_task])
    ax = fig.add_subplot(grid[:, 3])
    ax.imshow(room_frame)
    ax.set_axis_off()
    ax.set_title("room-view camera", fontsize=8)
    fig.suptitle(f"Six navigation tasks in warehouse {warehouse.env_id} with CRATE demonstrations", fontsize=10)
    fig.tight_layout()
    return save_png(fig, path)


def warehouse_tasks_figure(
    warehouse: Warehouse, tasks: Iterable[Task], trajectories: pa.Table, path: Path, size: int = 384
) -> Path:
    """The figure of ``warehouse``: its tasks among ``tasks``, its demonstrations among ``trajectories``
    (a crate trajectories table), and a room-view frame rendered at ``size`` px from the start centre."""
    from lvla.crate.tables import column_arrays
    from lvla.sim.model import complete_mjcf
    from lvla.sim.render import SceneRenderer

    paths: dict[int, list[np.ndarray]] = {}
    for env, task, pos in zip(
        trajectories.column("env_id").to_pylist(),
        trajectories.column("task_id").to_pylist(),
        column_arrays(trajectories, "position"),
        strict=True,
    ):
        if env == warehouse.env_id:
            paths.setdefault(task, []).append(pos)
    with SceneRenderer(complete_mjcf(warehouse), size) as renderer:
        frame = renderer.render(np.array([[*warehouse.start_centre, 0.0]]))["room"][0]
    own = sorted((t for t in tasks if t.env_id == warehouse.env_id), key=lambda t: t.task_id)
    return tasks_figure(warehouse, own, paths, frame, path)
