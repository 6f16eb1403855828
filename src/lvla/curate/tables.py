"""Arrow schemas of the curate outputs (written from the DataFrames of :func:`lvla.curate.construct.curate`)."""

from __future__ import annotations

import pyarrow as pa


def _f(name: str, kind: pa.DataType) -> pa.Field:
    return pa.field(name, kind, nullable=False)


GROUPS_SCHEMA = pa.schema(
    [
        _f("formula_group_id", pa.int32()),
        _f("group_id", pa.int32()),
        _f("env_id", pa.int16()),
        _f("task_id", pa.int16()),
        _f("cell", pa.int16()),
        _f("formula_id", pa.int32()),
        _f("n", pa.int32()),
        _f("n_satisfying", pa.int32()),
        _f("n_violating", pa.int32()),
        _f("n_pairs", pa.int32()),
    ]
)
DEMOS_SCHEMA = pa.schema(
    [
        _f("traj_id", pa.int32()),
        _f("formula_id", pa.int32()),
        _f("group_id", pa.int32()),
        _f("window_starts", pa.list_(pa.int32())),
    ]
)
PAIRS_SCHEMA = pa.schema(
    [
        _f("pair_id", pa.int32()),
        _f("pos_traj_id", pa.int32()),
        _f("neg_traj_id", pa.int32()),
        _f("formula_id", pa.int32()),
        _f("group_id", pa.int32()),
        _f("env_id", pa.int16()),
        _f("task_id", pa.int16()),
        _f("start_distance", pa.float64()),
    ]
)
PRETRAIN_SCHEMA = pa.schema(
    [_f("traj_id", pa.int32()), _f("formula_id", pa.int32()), _f("rho", pa.float64()), _f("part", pa.string())]
)
ENTRIES_SCHEMA = pa.schema(
    [
        _f("entry_id", pa.int32()),
        _f("split", pa.string()),
        _f("env_id", pa.int16()),
        _f("task_id", pa.int16()),
        _f("formula_id", pa.int32()),
        _f("seed", pa.uint64()),
        _f("initial_states", pa.list_(pa.list_(pa.float64(), 3))),
    ]
)
