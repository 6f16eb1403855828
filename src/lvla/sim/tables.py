"""The frames table of stage ``render``: one row per (trajectory, decision step, camera)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pyarrow as pa

STATE_FIELDS = ("x", "y", "z", "yaw", "vx", "vy", "vz")


def frames_schema(resolution: int) -> pa.Schema:
    """(traj_id, step, camera, image: uint8 H*W*3 row-major RGB, state: STATE_FIELDS)."""
    return pa.schema(
        [
            pa.field("traj_id", pa.int32(), nullable=False),
            pa.field("step", pa.int32(), nullable=False),
            pa.field("camera", pa.string(), nullable=False),
            pa.field("image", pa.list_(pa.uint8(), resolution * resolution * 3), nullable=False),
            pa.field("state", pa.list_(pa.float64(), len(STATE_FIELDS)), nullable=False),
        ]
    )


def frames_table(ids: list, steps: list, cameras: list, images: list, states: list, resolution: int) -> pa.Table:
    """Rows of :func:`frames_schema` from per-frame lists (images flattened, states of STATE_FIELDS)."""
    width = resolution * resolution * 3
    pixels = np.concatenate(images) if images else np.zeros(0, dtype=np.uint8)
    state = np.concatenate(states) if states else np.zeros(0)
    return pa.table(
        {
            "traj_id": pa.array(ids, pa.int32()),
            "step": pa.array(steps, pa.int32()),
            "camera": pa.array(cameras, pa.string()),
            "image": pa.FixedSizeListArray.from_arrays(pa.array(pixels, pa.uint8()), width),
            "state": pa.FixedSizeListArray.from_arrays(pa.array(state, pa.float64()), len(STATE_FIELDS)),
        },
        schema=frames_schema(resolution),
    )


def images_of(table: pa.Table, resolution: int) -> np.ndarray:
    """The image column as uint8 (N, H, W, 3)."""
    flat = table.column("image").combine_chunks().values.to_numpy()
    return flat.reshape(-1, resolution, resolution, 3)


def shard_path(folder: Path, index: int) -> Path:
    """Where stage ``render`` writes frame shard ``index``."""
    return Path(folder) / f"frames-{index:04d}.parquet"


def shard_paths(folder: Path) -> list[Path]:
    """Every frame shard in ``folder``, in index order."""
    return sorted(Path(folder).glob("frames-*.parquet"))
