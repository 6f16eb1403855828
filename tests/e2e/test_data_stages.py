"""`dvc repro monitor` end to end on the tiny profile: scenes -> crate -> monitor, with formulas."""

from __future__ import annotations

import json

import numpy as np
import pytest

from lvla.artifacts import read_table
from lvla.crate.tables import TRAJECTORIES_SCHEMA, trajectories_from_table
from lvla.monitor.tables import ROBUSTNESS_SCHEMA
from lvla.scenes.tables import ENVS_SCHEMA, TASKS_SCHEMA
from lvla.stl.tables import BANK_SCHEMA

pytestmark = pytest.mark.e2e


def _ran(proc, stage):
    return f"Running stage '{stage}'" in proc.stdout


def test_monitor_chain_and_selective_reruns(tiny_repo):
    first = tiny_repo.dvc("repro", "monitor")
    for stage in ("formulas", "scenes", "crate", "monitor"):
        assert _ran(first, stage), first.stdout
    art = tiny_repo.path / "artifacts"
    envs = read_table(art / "scenes/envs.parquet", ENVS_SCHEMA, "scenes")
    tasks = read_table(art / "scenes/tasks.parquet", TASKS_SCHEMA, "scenes")
    assert envs.num_rows == 2 and tasks.num_rows == 12
    assert len(list((art / "scenes/mjcf").glob("*.xml"))) == 2
    trajectories = trajectories_from_table(read_table(art / "crate/trajectories.parquet", TRAJECTORIES_SCHEMA, "crate"))
    summary = json.loads((art / "crate/summary.json").read_text())
    assert summary["totals"]["trajectories_kept"] == len(trajectories) > 0
    assert all(abs(np.abs(t.velocity[[0, -1]]).max()) < 1e-6 for t in trajectories)
    rho = read_table(art / "monitor/robustness.parquet", ROBUSTNESS_SCHEMA, "monitor")
    bank = read_table(art / "formulas/bank.parquet", BANK_SCHEMA, "formulas")
    assert rho.num_rows == len(trajectories) * bank.num_rows
    assert "rtamt spot check max |diff| 0" in first.stdout

    tiny_repo.set_param("monitor.rtamt_check_pairs", 10)  # a monitor param: only monitor reruns
    second = tiny_repo.dvc("repro", "monitor")
    assert _ran(second, "monitor") and not any(_ran(second, s) for s in ("formulas", "scenes", "crate"))

    before = (art / "crate/trajectories.parquet").read_bytes()
    tiny_repo.set_param("orchestration.workers", 1)  # changes no result: nothing reruns
    assert not any(_ran(tiny_repo.dvc("repro", "monitor"), s) for s in ("scenes", "crate", "monitor"))
    tiny_repo.dvc("repro", "--force", "crate")  # one worker now: the same bytes
    assert (art / "crate/trajectories.parquet").read_bytes() == before


def test_missing_upstream_artifact_names_the_stage(tiny_repo):
    tiny_repo.dvc("repro", "scenes")
    (tiny_repo.path / "artifacts/scenes/tasks.parquet").unlink()
    failed = tiny_repo.run("python", "pipeline/crate.py", check=False)
    assert failed.returncode == 1
    assert "missing artifact artifacts/scenes/tasks.parquet" in failed.stderr and "dvc repro scenes" in failed.stderr
