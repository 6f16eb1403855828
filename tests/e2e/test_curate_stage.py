"""Stages `curate` and `pretrain_encoder` of the tiny run; a rule that removes everything fails clearly."""

from __future__ import annotations

import json

import pytest

from lvla.artifacts import read_table
from lvla.curate.tables import DEMOS_SCHEMA, ENTRIES_SCHEMA, GROUPS_SCHEMA, PAIRS_SCHEMA, PRETRAIN_SCHEMA
from lvla.models.encoder_checkpoint import load_encoder

pytestmark = pytest.mark.e2e


def test_curate_and_pretrain_encoder_outputs(pipeline):
    repo, run = pipeline
    assert "formula-groups" in run.stdout and "pretrain_encoder: E_STL pre-trained" in run.stdout
    metrics = json.loads((repo.path / "reports/metrics/pretrain_encoder.json").read_text())
    assert 0.0 <= metrics["validation_sign_accuracy"] <= 1.0 and metrics["epochs"] == 2
    encoder = load_encoder(repo.path / "artifacts/models/stl_encoder.pt")
    assert encoder.encode(["eventually[0:10](x >= 1.0)"], ("x", "y", "z")).shape == (1, 16)
    art = repo.path / "artifacts/curate"
    tables = {
        name: read_table(art / f"{name}.parquet", schema, "curate")
        for name, schema in (
            ("groups", GROUPS_SCHEMA),
            ("demos", DEMOS_SCHEMA),
            ("pairs", PAIRS_SCHEMA),
            ("pretrain", PRETRAIN_SCHEMA),
            ("eval_entries", ENTRIES_SCHEMA),
        )
    }
    assert all(t.num_rows > 0 for t in tables.values())
    stats = json.loads((art / "stats.json").read_text())
    assert stats["ours"]["formula_groups"] == tables["groups"].num_rows
    assert stats["ours"]["entries"] == {"seen": 3, "unseen_parameter": 3, "unseen_structure": 2}
    assert stats["paper"]["preference_pairs"] == 13494


def test_a_rule_that_removes_everything_names_the_param(ran_repo):
    ran_repo.set_param("curate.max_start_distance", 1e-9)
    failed = ran_repo.dvc("repro", "--single-item", "curate", check=False)
    assert failed.returncode != 0 and "Traceback" not in failed.stderr + failed.stdout
    assert "pair rule G admits no pair; relax curate.max_start_distance" in failed.stderr + failed.stdout
