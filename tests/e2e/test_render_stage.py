"""Stage `render` of the tiny run: one shard per 10 trajectories, both cameras at every decision step."""

from __future__ import annotations

import pyarrow.parquet as pq
import pytest

from lvla.artifacts import read_table
from lvla.crate.tables import TRAJECTORIES_SCHEMA
from lvla.sim.frames import decision_steps
from lvla.sim.tables import frames_schema, images_of, shard_paths

pytestmark = pytest.mark.e2e


def test_render_outputs(pipeline):
    repo = pipeline[0]
    art, params = repo.path / "artifacts", repo.params()
    trajectories = read_table(art / "crate/trajectories.parquet", TRAJECTORIES_SCHEMA, "crate")
    shards = shard_paths(art / "render")
    assert len(shards) == -(-trajectories.num_rows // 10)  # tiny profile: 10 trajectories per shard
    tables = [pq.read_table(p) for p in shards]
    assert all(t.schema.equals(frames_schema(32)) for t in tables)
    r, episode = params["render"], params["monitor"]["episode_steps"]
    steps = [
        decision_steps(n, r["stride"], episode, r["hover_stride"]) for n in trajectories.column("n_samples").to_pylist()
    ]
    assert sum(t.num_rows for t in tables) == 2 * sum(len(s) for s in steps)  # both cameras, flight and hover
    assert max(max(t.column("step").to_pylist()) for t in tables) < episode
    assert images_of(tables[0], 32).std() > 10  # real pictures, not blank frames
