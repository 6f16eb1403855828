"""The data stages of the tiny run (scenes -> crate -> monitor, formulas), their params and missing inputs."""

from __future__ import annotations

import json

import numpy as np
import pytest

from lvla.artifacts import read_table
from lvla.crate.tables import TRAJECTORIES_SCHEMA, trajectories_from_table
from lvla.monitor.tables import ROBUSTNESS_SCHEMA
from lvla.scenes.tables import ENVS_SCHEMA, TASKS_SCHEMA
from lvla.stl.tables import BANK_SCHEMA
from tests.e2e.conftest import ran

pytestmark = pytest.mark.e2e


def test_scenes_crate_and_monitor_outputs(pipeline):
    repo, first = pipeline
    art = repo.path / "artifacts"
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


def test_params_stale_only_their_stages_and_orchestration_none(ran_repo):
    pairs = ran_repo.params()["monitor"]["rtamt_check_pairs"]
    ran_repo.set_param("monitor.rtamt_check_pairs", pairs + 1)
    assert ran_repo.stale() == {"monitor"}
    ran_repo.set_param("monitor.rtamt_check_pairs", pairs)
    ran_repo.set_param("orchestration.runner", "processes")  # changes no result
    ran_repo.set_param("orchestration.workers", 2)
    ran_repo.set_param("tracking.experiment", "elsewhere")
    assert not ran_repo.stale()
    before = (ran_repo.path / "artifacts/crate/trajectories.parquet").read_bytes()
    ran_repo.dvc("repro", "--force", "--single-item", "crate")  # two worker processes now: the same bytes
    assert (ran_repo.path / "artifacts/crate/trajectories.parquet").read_bytes() == before
    assert not ran_repo.stale()


def test_missing_upstream_artifact_names_the_stage(ran_repo):
    (ran_repo.path / "artifacts/scenes/tasks.parquet").unlink()
    failed = ran_repo.run(*ran_repo.locked_cmd("crate"), check=False)
    assert failed.returncode == 1 and "Traceback" not in failed.stderr
    assert "missing artifact artifacts/scenes/tasks.parquet" in failed.stderr and "dvc repro scenes" in failed.stderr


def test_a_stage_script_without_its_paths_says_how_to_run_it(ran_repo):
    failed = ran_repo.run("python", "pipeline/crate.py", check=False)
    assert failed.returncode == 2 and "the following arguments are required: --envs" in failed.stderr


def test_formulas_rerun_on_their_params_only(ran_repo):
    bank = ran_repo.path / "artifacts/formulas/bank.parquet"
    before = bank.read_bytes()
    ran_repo.set_param("formulas.per_structure.unseen_parameter", 2)
    assert "formulas" in ran_repo.stale()
    assert ran(ran_repo.dvc("repro", "--single-item", "formulas")) == {"formulas"}
    assert bank.read_bytes() != before
