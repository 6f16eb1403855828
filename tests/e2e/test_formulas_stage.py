"""`dvc repro formulas` end to end on the tiny profile, in a temporary copy of the repository."""

from __future__ import annotations

import pytest

from lvla.artifacts import read_parquet
from lvla.stl.parser import parse
from lvla.stl.tables import BANK_SCHEMA, split_counts

pytestmark = pytest.mark.e2e


def test_formulas_stage_runs_caches_and_reruns_on_param_change(tiny_repo):
    first = tiny_repo.dvc("repro", "formulas")
    assert "formulas:" in first.stdout and "over 90 structures" in first.stdout
    bank_path = tiny_repo.path / "artifacts/formulas/bank.parquet"
    bank = read_parquet(bank_path, BANK_SCHEMA, stage="formulas")
    assert split_counts(bank) == {"train": 87 * 2, "unseen_parameter": 87, "unseen_structure": 3 * 6}
    assert all(parse(t) is not None for t in bank.text) and bank.horizon.max() <= 60
    assert (tiny_repo.path / "mlflow.db").exists()

    cached = tiny_repo.dvc("repro", "formulas")
    assert "didn't change" in cached.stdout and "formulas:" not in cached.stdout

    before = bank_path.read_bytes()
    tiny_repo.set_param("formulas.per_structure.unseen_parameter", 2)
    rerun = tiny_repo.dvc("repro", "formulas")
    assert "formulas:" in rerun.stdout
    assert bank_path.read_bytes() != before

    tiny_repo.set_param("orchestration.workers", 1)  # changes no result: no rerun
    assert "didn't change" in tiny_repo.dvc("repro", "formulas").stdout


def test_bad_params_fail_with_one_message_and_write_nothing(tiny_repo):
    tiny_repo.set_param("formulas.min_window", 0)
    failed = tiny_repo.dvc("repro", "formulas", check=False)
    assert failed.returncode != 0
    assert "formulas.min_window: Input should be greater than or equal to 1" in failed.stderr + failed.stdout
    assert "Traceback" not in failed.stderr + failed.stdout
    assert not (tiny_repo.path / "artifacts/formulas/bank.parquet").exists()
