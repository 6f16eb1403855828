"""Arrow schemas and exact round trips of lvla.scenes.tables."""

from __future__ import annotations

import io

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from lvla.scenes.tables import (
    ENVS_SCHEMA,
    TASKS_SCHEMA,
    envs_table,
    tasks_from_table,
    tasks_table,
    warehouses_from_table,
)
from lvla.scenes.tasks import make_tasks
from lvla.scenes.warehouse import generate_warehouse
from tests.defaults import scene_config


@pytest.fixture(scope="module")
def scenes():
    warehouses = [generate_warehouse(i, scene_config(), np.random.default_rng(i)) for i in range(4)]
    tasks = [t for w in warehouses for t in make_tasks(w, np.random.default_rng(100 + w.env_id))]
    return warehouses, tasks


def _parquet_bytes(table: pa.Table) -> bytes:
    sink = io.BytesIO()
    pq.write_table(table, sink)
    return sink.getvalue()


def test_schemas_are_explicit():
    assert ENVS_SCHEMA.names == [
        "env_id",
        "workspace_lo",
        "workspace_hi",
        "start_lo",
        "start_hi",
        "obstacles",
        "targets",
    ]
    assert ENVS_SCHEMA.field("env_id").type == pa.int32()
    assert ENVS_SCHEMA.field("start_lo").type == pa.list_(pa.float64(), 3)
    obstacle = ENVS_SCHEMA.field("obstacles").type.value_type
    assert [f.name for f in obstacle] == ["name", "kind", "color", "rgba", "lo", "hi"]
    assert obstacle.field("rgba").type == pa.list_(pa.float64(), 4)
    target = ENVS_SCHEMA.field("targets").type.value_type
    assert [f.name for f in target] == ["target_id", "name", "anchor", "lo", "hi"]
    assert target.field("anchor").type == pa.int32()
    assert TASKS_SCHEMA.names == ["env_id", "task_id", "family", "target_ids", "instruction"]
    assert TASKS_SCHEMA.field("target_ids").type.value_type == pa.int32()


def test_round_trip_is_exact(scenes):
    warehouses, tasks = scenes
    envs, task_rows = envs_table(warehouses), tasks_table(tasks)
    assert envs.schema == ENVS_SCHEMA and task_rows.schema == TASKS_SCHEMA
    assert envs.num_rows == 4 and task_rows.num_rows == 24
    assert warehouses_from_table(envs) == warehouses
    assert tasks_from_table(task_rows) == tasks


def test_round_trip_through_parquet(scenes):
    warehouses, tasks = scenes
    envs = pq.read_table(io.BytesIO(_parquet_bytes(envs_table(warehouses))))
    task_rows = pq.read_table(io.BytesIO(_parquet_bytes(tasks_table(tasks))))
    assert warehouses_from_table(envs) == warehouses
    assert tasks_from_table(task_rows) == tasks
    assert warehouses_from_table(envs.select(list(reversed(envs.column_names)))) == warehouses


def test_identical_input_gives_identical_bytes(scenes):
    warehouses, tasks = scenes
    again = [generate_warehouse(i, scene_config(), np.random.default_rng(i)) for i in range(4)]
    assert envs_table(warehouses).schema.metadata is None
    assert _parquet_bytes(envs_table(warehouses)) == _parquet_bytes(envs_table(again))
    assert _parquet_bytes(tasks_table(tasks)) == _parquet_bytes(tasks_table(list(tasks)))


def test_missing_column_is_reported(scenes):
    warehouses, _ = scenes
    with pytest.raises(ValueError, match="targets"):
        warehouses_from_table(envs_table(warehouses).drop_columns(["targets"]))


def test_empty_tables():
    assert envs_table([]).schema == ENVS_SCHEMA and warehouses_from_table(envs_table([])) == []
    assert tasks_from_table(tasks_table([])) == []
