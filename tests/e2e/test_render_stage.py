"""Stage `render` of the tiny run: one shard per 10 trajectories, both cameras at every decision step."""

from __future__ import annotations

import pyarrow.parquet as pq
import pytest

from lvla.artifacts import read_table
from lvla.crate.tables import TRAJECTORIES_SCHEMA
from lvla.sim.tables import frames_schema, images_of, shard_paths

pytestmark = pytest.mark.e2e


def test_render_outputs(pipeline):
    art = pipeline[0].path / "artifacts"
    trajectories = read_table(art / "crate/trajectories.parquet", TRAJECTORIES_SCHEMA, "crate")
    shards = shard_paths(art / "render")
    assert len(shards) == -(-trajectories.num_rows // 10)  # tiny profile: 10 trajectories per shard
    tables = [pq.read_table(p) for p in shards]
    assert all(t.schema.equals(frames_schema(32)) for t in tables)
    expected = sum(2 * -(-n // 20) for n in trajectories.column("n_samples").to_pylist())  # stride 20, two cameras
    assert sum(t.num_rows for t in tables) == expected
    assert images_of(tables[0], 32).std() > 10  # real pictures, not blank frames
