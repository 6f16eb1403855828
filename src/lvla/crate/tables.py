"""The trajectories table of stage ``crate``: one row per certified demonstration.

Besides the 10 Hz samples (time, position, velocity, acceleration) every row keeps the spline
itself (segment durations and control points), so a checker can re-sample it at any resolution.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
import pyarrow as pa

from lvla.crate.model import Trajectory

VEC3 = pa.list_(pa.float64(), 3)
TRAJECTORIES_SCHEMA = pa.schema(
    [
        pa.field("traj_id", pa.int32(), nullable=False),
        pa.field("env_id", pa.int16(), nullable=False),
        pa.field("task_id", pa.int16(), nullable=False),
        pa.field("route", pa.int16(), nullable=False),
        pa.field("timing", pa.int16(), nullable=False),
        pa.field("draw", pa.int16(), nullable=False),
        pa.field("seed", pa.uint64(), nullable=False),
        pa.field("duration", pa.float64(), nullable=False),  # T, s
        pa.field("n_samples", pa.int32(), nullable=False),
        pa.field("time", pa.list_(pa.float64()), nullable=False),
        pa.field("position", pa.list_(VEC3), nullable=False),
        pa.field("velocity", pa.list_(VEC3), nullable=False),
        pa.field("acceleration", pa.list_(VEC3), nullable=False),
        pa.field("target_times", pa.list_(pa.float64()), nullable=False),  # τ_k, s
        pa.field("degree", pa.int8(), nullable=False),
        pa.field("durations", pa.list_(pa.float64()), nullable=False),  # Δ_q, s
        pa.field("control_points", pa.list_(VEC3), nullable=False),  # M*(d+1) points, segment-major
    ]
)


def _vec3(values: np.ndarray) -> pa.Array:
    flat = pa.array(np.ascontiguousarray(values, dtype=np.float64).ravel())
    return pa.FixedSizeListArray.from_arrays(flat, 3)


def _list_of(arrays: Sequence[np.ndarray], vec3: bool) -> pa.Array:
    offsets = pa.array(np.concatenate([[0], np.cumsum([len(a) for a in arrays])]).astype(np.int32))
    flat = np.concatenate(arrays) if arrays else np.zeros((0, 3) if vec3 else 0)
    values = _vec3(flat) if vec3 else pa.array(np.asarray(flat, dtype=np.float64))
    return pa.ListArray.from_arrays(offsets, values)


def trajectories_table(trajectories: Sequence[Trajectory], first_id: int = 0) -> pa.Table:
    """Rows for ``trajectories``, ids first_id, first_id + 1, ... in the given order."""
    t = trajectories
    ctrl = [tr.control_points.reshape(-1, 3) for tr in t]
    columns = {
        "traj_id": pa.array(np.arange(first_id, first_id + len(t), dtype=np.int32)),
        "env_id": pa.array([tr.env_id for tr in t], pa.int16()),
        "task_id": pa.array([tr.task_id for tr in t], pa.int16()),
        "route": pa.array([tr.route for tr in t], pa.int16()),
        "timing": pa.array([tr.timing for tr in t], pa.int16()),
        "draw": pa.array([tr.draw for tr in t], pa.int16()),
        "seed": pa.array([tr.seed for tr in t], pa.uint64()),
        "duration": pa.array([tr.duration for tr in t], pa.float64()),
        "n_samples": pa.array([len(tr.time) for tr in t], pa.int32()),
        "time": _list_of([tr.time for tr in t], vec3=False),
        "position": _list_of([tr.position for tr in t], vec3=True),
        "velocity": _list_of([tr.velocity for tr in t], vec3=True),
        "acceleration": _list_of([tr.acceleration for tr in t], vec3=True),
        "target_times": _list_of([np.asarray(tr.target_times) for tr in t], vec3=False),
        "degree": pa.array([tr.control_points.shape[1] - 1 for tr in t], pa.int8()),
        "durations": _list_of([tr.durations for tr in t], vec3=False),
        "control_points": _list_of(ctrl, vec3=True),
    }
    return pa.table(columns, schema=TRAJECTORIES_SCHEMA)


def column_arrays(table: pa.Table, name: str) -> list[np.ndarray]:
    """A list column as one numpy array per row ((n, 3) for vector columns)."""
    column = table.column(name).combine_chunks()
    offsets = column.offsets.to_numpy()
    values = column.values
    flat = values.values.to_numpy().reshape(-1, 3) if pa.types.is_fixed_size_list(values.type) else values.to_numpy()
    return [flat[offsets[i] : offsets[i + 1]] for i in range(len(column))]


def trajectories_from_table(table: pa.Table) -> list[Trajectory]:
    """The rows back as :class:`Trajectory` objects (exact round trip)."""
    cols = {
        name: column_arrays(table, name)
        for name in ("time", "position", "velocity", "acceleration", "target_times", "durations", "control_points")
    }
    scalars = table.select(["env_id", "task_id", "route", "timing", "draw", "seed", "degree"]).to_pydict()
    out = []
    for i in range(table.num_rows):
        d = scalars["degree"][i]
        out.append(
            Trajectory(
                scalars["env_id"][i],
                scalars["task_id"][i],
                scalars["route"][i],
                scalars["timing"][i],
                scalars["draw"][i],
                scalars["seed"][i],
                cols["durations"][i],
                cols["control_points"][i].reshape(-1, d + 1, 3),
                cols["target_times"][i],
                cols["time"][i],
                cols["position"][i],
                cols["velocity"][i],
                cols["acceleration"][i],
            )
        )
    return out


def starts_frame(table: pa.Table) -> pd.DataFrame:
    """traj_id, env_id, task_id, n_samples and the start position (sx, sy, sz) of every trajectory."""
    frame = table.select(["traj_id", "env_id", "task_id", "n_samples"]).to_pandas()
    first = np.stack([p[0] for p in column_arrays(table, "position")]) if table.num_rows else np.zeros((0, 3))
    return frame.assign(sx=first[:, 0], sy=first[:, 1], sz=first[:, 2])
