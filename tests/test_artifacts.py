"""Atomic writes, schema checks, and errors that name the stage to rerun."""

from __future__ import annotations

import os

import pandas as pd
import pyarrow as pa
import pytest
import torch

from lvla.artifacts import (
    ArtifactError,
    atomic_path,
    load_checkpoint,
    read_json,
    read_parquet,
    save_checkpoint,
    to_table,
    write_json,
    write_parquet,
)

SCHEMA = pa.schema([pa.field("id", pa.int32(), nullable=False), pa.field("pos", pa.list_(pa.float64(), 3))])
DATA = pd.DataFrame({"pos": [[0.0, 1.0, 2.0], [3.0, 4.0, 5.0]], "id": [1, 2]})


def test_parquet_round_trip_with_exact_schema(tmp_path):
    path = write_parquet(DATA, tmp_path / "a" / "t.parquet", SCHEMA)
    back = read_parquet(path, SCHEMA, stage="demo")
    assert back.columns.tolist() == ["id", "pos"] and back.id.tolist() == [1, 2]
    assert back.pos[1].tolist() == [3.0, 4.0, 5.0]
    assert [p.name for p in path.parent.iterdir()] == ["t.parquet"]  # no temp file left


def test_identical_tables_give_identical_bytes(tmp_path):
    a = write_parquet(DATA, tmp_path / "a.parquet", SCHEMA).read_bytes()
    b = write_parquet(DATA.copy(), tmp_path / "b.parquet", SCHEMA).read_bytes()
    assert a == b


def test_write_rejects_a_table_that_does_not_fit_its_schema(tmp_path):
    with pytest.raises(ValueError, match=r"missing columns \['pos'\]"):
        write_parquet(DATA[["id"]], tmp_path / "t.parquet", SCHEMA)
    with pytest.raises(ValueError, match="does not match its schema"):
        write_parquet(DATA.assign(pos=[[0.0, 1.0], [1.0]]), tmp_path / "t.parquet", SCHEMA)
    assert not (tmp_path / "t.parquet").exists()


def test_missing_truncated_and_foreign_files_name_the_stage(tmp_path):
    path = tmp_path / "t.parquet"
    with pytest.raises(ArtifactError, match=r"missing artifact .*t.parquet.*stage 'demo'.*dvc repro demo"):
        read_parquet(path, SCHEMA, stage="demo")
    write_parquet(DATA, path, SCHEMA)
    path.write_bytes(path.read_bytes()[: len(path.read_bytes()) // 2])
    with pytest.raises(ArtifactError, match=r"truncated or corrupted.*dvc repro demo"):
        read_parquet(path, SCHEMA, stage="demo")
    other = pa.schema([pa.field("id", pa.int64(), nullable=False)])
    write_parquet(pd.DataFrame({"id": [1]}), path, other)
    with pytest.raises(ArtifactError, match=r"does not have the schema stage 'demo' writes"):
        read_parquet(path, SCHEMA, stage="demo")


def test_a_failed_write_keeps_the_previous_file(tmp_path):
    path = tmp_path / "t.json"
    write_json({"v": 1}, path)
    with pytest.raises(RuntimeError), atomic_path(path) as tmp:
        tmp.write_text('{"v": ')
        raise RuntimeError("killed mid-write")
    assert read_json(path, stage="demo") == {"v": 1}
    assert os.listdir(tmp_path) == ["t.json"]


def test_json_errors(tmp_path):
    path = tmp_path / "s.json"
    path.write_text("{not json")
    with pytest.raises(ArtifactError, match="truncated or corrupted"):
        read_json(path, stage="crate")


def test_checkpoint_round_trip_and_safe_load(tmp_path):
    state = {"weights": {"w": torch.arange(4.0)}, "config": {"width": 8}, "stats": [1.0, 2.0]}
    path = save_checkpoint(state, tmp_path / "m.pt")
    back = load_checkpoint(path, stage="train")
    assert torch.equal(back["weights"]["w"], state["weights"]["w"]) and back["config"] == {"width": 8}

    class Evil:
        def __reduce__(self):
            return (print, ("pwned",))

    torch.save({"x": Evil()}, tmp_path / "evil.pt")
    with pytest.raises(ArtifactError, match="truncated or corrupted"):  # weights_only refuses the object
        load_checkpoint(tmp_path / "evil.pt", stage="train")
    (tmp_path / "cut.pt").write_bytes(path.read_bytes()[:50])
    with pytest.raises(ArtifactError, match="dvc repro train"):
        load_checkpoint(tmp_path / "cut.pt", stage="train")


def test_the_same_checkpoint_state_gives_the_same_bytes(tmp_path):
    state = {"weights": {"w": torch.arange(6.0).view(2, 3)}, "config": {"width": 3}}
    a = save_checkpoint(state, tmp_path / "a.pt").read_bytes()
    b = save_checkpoint({k: dict(v) for k, v in state.items()}, tmp_path / "b.pt").read_bytes()
    assert a == b  # not named after the random temporary file


def test_data_frames_with_numpy_list_cells_and_arrow_tables_convert_alike():
    import numpy as np

    schema = pa.schema(
        [
            pa.field("id", pa.int16(), nullable=False),
            pa.field("starts", pa.list_(pa.list_(pa.float64(), 3)), nullable=False),
        ]
    )
    frame = pd.DataFrame({"starts": [np.zeros((2, 3)), np.ones((1, 3))], "id": np.array([7, 8], dtype=np.int64)})
    table = to_table(frame, schema)
    assert table.schema == schema and table.column("starts").to_pylist()[1] == [[1.0, 1.0, 1.0]]
    assert to_table(table, schema).equals(table)
    with pytest.raises(ValueError, match="does not match its schema"):
        to_table(frame.assign(id=[7, 2**20]), schema)  # does not fit int16
