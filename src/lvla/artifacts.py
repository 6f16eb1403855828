"""Artifacts: atomic writes, explicit Arrow schemas, and reads that name the stage to rerun.

Every write goes to a temporary file in the destination directory and is renamed over the
target (``os.replace`` is atomic on POSIX), so a stage killed mid-write leaves the previous
file or none, never a truncated one. Parquet files carry exactly the declared schema (no
pandas metadata), so identical tables give byte-identical files.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from lvla.errors import ArtifactError


@contextlib.contextmanager
def atomic_path(path: Path | str) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; on success rename it over ``path``, else delete it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        os.replace(tmp_path, path)
    finally:
        tmp_path.unlink(missing_ok=True)


def _column(values: pd.Series, kind: pa.DataType) -> pa.Array:
    """One DataFrame column as an Arrow array of ``kind``; list cells may be numpy arrays (nested ones too)."""
    if pa.types.is_list(kind) or pa.types.is_fixed_size_list(kind):
        return pa.array([np.asarray(v).tolist() for v in values], type=kind)
    return pa.array(values.to_numpy(), type=kind)


def to_table(data: pd.DataFrame | pa.Table, schema: pa.Schema) -> pa.Table:
    """``data`` as an Arrow table with exactly ``schema`` (columns reordered, types cast safely)."""
    names = list(data.column_names) if isinstance(data, pa.Table) else [str(c) for c in data.columns]
    missing = [f.name for f in schema if f.name not in names]
    extra = [n for n in names if n not in schema.names]
    if missing or extra:
        raise ValueError(f"table does not match its schema: missing columns {missing}, unexpected columns {extra}")
    try:
        if isinstance(data, pa.Table):
            return data.select(schema.names).cast(schema, safe=True).replace_schema_metadata(None)
        return pa.table({f.name: _column(data[f.name], f.type) for f in schema}, schema=schema)
    except (pa.ArrowInvalid, pa.ArrowTypeError, pa.ArrowNotImplementedError) as err:
        raise ValueError(f"table does not match its schema: {err}") from None


def write_parquet(data: pd.DataFrame | pa.Table, path: Path | str, schema: pa.Schema) -> Path:
    """Write ``data`` atomically as Parquet with exactly ``schema``."""
    table = to_table(data, schema)
    with atomic_path(path) as tmp:
        pq.write_table(table, tmp, compression="zstd")
    return Path(path)


def read_parquet(path: Path | str, schema: pa.Schema, stage: str) -> pd.DataFrame:
    """Read a Parquet artifact written by ``stage`` and check it has ``schema``."""
    return read_table(path, schema, stage).to_pandas()


def read_table(path: Path | str, schema: pa.Schema, stage: str, columns: list[str] | None = None) -> pa.Table:
    """As :func:`read_parquet`, returning the Arrow table (only ``columns`` when given)."""
    path = Path(path)
    _require(path, stage)
    try:
        found = pq.read_schema(path)
        if not found.equals(schema, check_metadata=False):
            raise ArtifactError(
                f"{path} does not have the schema stage '{stage}' writes (found {_describe(found)}, expected "
                f"{_describe(schema)}); it was written by other code: rerun `dvc repro {stage}`"
            )
        return pq.read_table(path, columns=columns)
    except (OSError, pa.ArrowException) as err:
        raise ArtifactError(f"{path} is truncated or corrupted ({err}); rerun `dvc repro {stage}`") from None


def write_json(data: Any, path: Path | str) -> Path:
    """Write ``data`` atomically as indented JSON with sorted keys (stable bytes)."""
    with atomic_path(path) as tmp:
        tmp.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n")
    return Path(path)


def read_json(path: Path | str, stage: str) -> Any:
    """Read a JSON artifact written by ``stage``."""
    path = Path(path)
    _require(path, stage)
    try:
        return json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise ArtifactError(f"{path} is truncated or corrupted ({err}); rerun `dvc repro {stage}`") from None


def save_checkpoint(state: dict[str, Any], path: Path | str) -> Path:
    """Save a checkpoint (tensors, plain config and statistics) atomically with torch.save.

    torch names the zip's root folder after the file it is given, and the temporary file's name is random;
    through an open file object the root is always ``archive``, so the same state gives the same bytes
    and a retrained stage with identical weights leaves every dependant cached.
    """
    import torch

    with atomic_path(path) as tmp, tmp.open("wb") as file:
        torch.save(state, file)
    return Path(path)


def load_checkpoint(path: Path | str, stage: str) -> dict[str, Any]:
    """Load a checkpoint with ``weights_only=True`` (no arbitrary code runs on load)."""
    import torch

    path = Path(path)
    _require(path, stage)
    try:
        return torch.load(path, map_location="cpu", weights_only=True)
    except Exception as err:  # torch raises many types for a damaged zip or pickle
        raise ArtifactError(f"{path} is truncated or corrupted ({err}); rerun `dvc repro {stage}`") from None


def _require(path: Path, stage: str) -> None:
    if not path.is_file():
        raise ArtifactError(f"missing artifact {path}: it is written by stage '{stage}'; run `dvc repro {stage}`")


def _describe(schema: pa.Schema) -> str:
    return "(" + ", ".join(f"{f.name}: {f.type}" for f in schema) + ")"
