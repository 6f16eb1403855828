"""Arrow tables of the ``scenes`` stage: one row per environment, one row per task.

The schemas are explicit and carry no pandas metadata, so identical warehouses and tasks give
byte-identical Parquet files. ``warehouses_from_table(envs_table(ws)) == ws`` and
``tasks_from_table(tasks_table(ts)) == ts`` hold exactly (floats are stored as float64).

``envs`` columns (lengths in metres, world frame, z up): env_id int32; workspace_lo, workspace_hi,
start_lo, start_hi fixed_size_list<float64, 3>; obstacles list<struct<name, kind, color, rgba[4], lo[3],
hi[3]>> in obstacle-index order; targets list<struct<target_id int32, name, anchor int32, lo[3], hi[3]>>
in id order (``anchor`` indexes ``obstacles``, -1 for the start pad).

``tasks`` columns: env_id int32, task_id int32, family string, target_ids list<int32> (visit order),
instruction string.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import pyarrow as pa

from lvla.artifacts import read_table
from lvla.scenes.model import Obstacle, Target, Task, Warehouse, vec3

VEC3 = pa.list_(pa.float64(), 3)
RGBA = pa.list_(pa.float64(), 4)
OBSTACLE_TYPE = pa.struct(
    [
        pa.field("name", pa.string(), nullable=False),
        pa.field("kind", pa.string(), nullable=False),
        pa.field("color", pa.string(), nullable=False),
        pa.field("rgba", RGBA, nullable=False),
        pa.field("lo", VEC3, nullable=False),
        pa.field("hi", VEC3, nullable=False),
    ]
)
TARGET_TYPE = pa.struct(
    [
        pa.field("target_id", pa.int32(), nullable=False),
        pa.field("name", pa.string(), nullable=False),
        pa.field("anchor", pa.int32(), nullable=False),
        pa.field("lo", VEC3, nullable=False),
        pa.field("hi", VEC3, nullable=False),
    ]
)
ENVS_SCHEMA = pa.schema(
    [
        pa.field("env_id", pa.int32(), nullable=False),
        pa.field("workspace_lo", VEC3, nullable=False),
        pa.field("workspace_hi", VEC3, nullable=False),
        pa.field("start_lo", VEC3, nullable=False),
        pa.field("start_hi", VEC3, nullable=False),
        pa.field("obstacles", pa.list_(pa.field("item", OBSTACLE_TYPE, nullable=False)), nullable=False),
        pa.field("targets", pa.list_(pa.field("item", TARGET_TYPE, nullable=False)), nullable=False),
    ]
)
TASKS_SCHEMA = pa.schema(
    [
        pa.field("env_id", pa.int32(), nullable=False),
        pa.field("task_id", pa.int32(), nullable=False),
        pa.field("family", pa.string(), nullable=False),
        pa.field("target_ids", pa.list_(pa.field("item", pa.int32(), nullable=False)), nullable=False),
        pa.field("instruction", pa.string(), nullable=False),
    ]
)


def _obstacle_row(o: Obstacle) -> dict:
    return {"name": o.name, "kind": o.kind, "color": o.color, "rgba": list(o.rgba), "lo": list(o.lo), "hi": list(o.hi)}


def _target_row(t: Target) -> dict:
    return {"target_id": t.target_id, "name": t.name, "anchor": t.anchor, "lo": list(t.lo), "hi": list(t.hi)}


def envs_table(warehouses: Iterable[Warehouse]) -> pa.Table:
    """One row per warehouse, schema :data:`ENVS_SCHEMA`."""
    rows = [
        {
            "env_id": w.env_id,
            "workspace_lo": list(w.workspace_lo),
            "workspace_hi": list(w.workspace_hi),
            "start_lo": list(w.start_lo),
            "start_hi": list(w.start_hi),
            "obstacles": [_obstacle_row(o) for o in w.obstacles],
            "targets": [_target_row(t) for t in w.targets],
        }
        for w in warehouses
    ]
    return pa.Table.from_pylist(rows, schema=ENVS_SCHEMA)


def tasks_table(tasks: Iterable[Task]) -> pa.Table:
    """One row per task, schema :data:`TASKS_SCHEMA`."""
    rows = [
        {
            "env_id": t.env_id,
            "task_id": t.task_id,
            "family": t.family,
            "target_ids": list(t.target_ids),
            "instruction": t.instruction,
        }
        for t in tasks
    ]
    return pa.Table.from_pylist(rows, schema=TASKS_SCHEMA)


def _require_schema(table: pa.Table, schema: pa.Schema, what: str) -> pa.Table:
    """The table cast to ``schema`` (columns selected by name); ValueError naming what is missing."""
    missing = [name for name in schema.names if name not in table.column_names]
    if missing:
        raise ValueError(f"{what} table lacks columns {missing}")
    return table.select(schema.names).cast(schema)


def warehouses_from_table(table: pa.Table) -> list[Warehouse]:
    """Inverse of :func:`envs_table`."""
    out = []
    for row in _require_schema(table, ENVS_SCHEMA, "envs").to_pylist():
        obstacles = tuple(
            Obstacle(o["name"], o["kind"], o["color"], tuple(o["rgba"]), vec3(o["lo"]), vec3(o["hi"]))
            for o in row["obstacles"]
        )
        targets = tuple(
            Target(t["target_id"], t["name"], t["anchor"], vec3(t["lo"]), vec3(t["hi"])) for t in row["targets"]
        )
        out.append(
            Warehouse(
                row["env_id"],
                vec3(row["workspace_lo"]),
                vec3(row["workspace_hi"]),
                obstacles,
                vec3(row["start_lo"]),
                vec3(row["start_hi"]),
                targets,
            )
        )
    return out


def tasks_from_table(table: pa.Table) -> list[Task]:
    """Inverse of :func:`tasks_table`."""
    return [
        Task(r["env_id"], r["task_id"], r["family"], tuple(r["target_ids"]), r["instruction"])
        for r in _require_schema(table, TASKS_SCHEMA, "tasks").to_pylist()
    ]


@dataclass(frozen=True)
class Scenes:
    """The scenes stage's warehouses by env id and tasks by (env id, task id)."""

    warehouses: dict[int, Warehouse]
    tasks: dict[tuple[int, int], Task]

    def task(self, env_id: int, task_id: int) -> Task:
        return self.tasks[(int(env_id), int(task_id))]


def read_warehouses(envs: Path) -> dict[int, Warehouse]:
    """The ``envs`` table of stage ``scenes`` as warehouses by env id (table order)."""
    return {w.env_id: w for w in warehouses_from_table(read_table(envs, ENVS_SCHEMA, "scenes"))}


def read_scenes(envs: Path, tasks: Path) -> Scenes:
    """The ``envs`` and ``tasks`` tables of stage ``scenes`` as objects keyed by id (table order)."""
    task_list = tasks_from_table(read_table(tasks, TASKS_SCHEMA, "scenes"))
    return Scenes(read_warehouses(envs), {(t.env_id, t.task_id): t for t in task_list})
