"""`dvc repro render` end to end on the tiny profile; identical pixels with one and two workers."""

from __future__ import annotations

import numpy as np
import pyarrow.parquet as pq
import pytest

from lvla.artifacts import read_table
from lvla.crate.tables import TRAJECTORIES_SCHEMA
from lvla.sim.tables import frames_schema, images_of

pytestmark = pytest.mark.e2e


def test_render_stage(tiny_repo):
    tiny_repo.dvc("repro", "render")
    art = tiny_repo.path / "artifacts"
    trajectories = read_table(art / "crate/trajectories.parquet", TRAJECTORIES_SCHEMA, "crate")
    shards = sorted((art / "render").glob("frames-*.parquet"))
    assert len(shards) == -(-trajectories.num_rows // 10)  # tiny profile: 10 trajectories per shard
    tables = [pq.read_table(p) for p in shards]
    assert all(t.schema.equals(frames_schema(32)) for t in tables)
    expected = sum(2 * -(-n // 20) for n in trajectories.column("n_samples").to_pylist())  # stride 20, two cameras
    assert sum(t.num_rows for t in tables) == expected
    images = images_of(tables[0], 32)
    assert images.std() > 10  # real pictures, not blank frames
    first = {p.name: p.read_bytes() for p in shards}

    tiny_repo.set_param("orchestration.workers", 1)
    tiny_repo.dvc("repro", "--force", "--single-item", "render")
    assert {p.name: p.read_bytes() for p in sorted((art / "render").glob("frames-*.parquet"))} == first
    assert np.array_equal(images_of(pq.read_table(shards[0]), 32), images)
