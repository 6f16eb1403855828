"""Stage `formulas` of the tiny run, and a bad params file failing with one message and writing nothing."""

from __future__ import annotations

import pytest

from lvla.artifacts import read_parquet
from lvla.stl.parser import parse
from lvla.stl.tables import BANK_SCHEMA, split_counts
from tests.e2e.conftest import ran

pytestmark = pytest.mark.e2e


def test_the_bank_of_the_tiny_run(pipeline):
    repo, first = pipeline
    assert "over 90 structures" in first.stdout
    bank = read_parquet(repo.path / "artifacts/formulas/bank.parquet", BANK_SCHEMA, stage="formulas")
    assert split_counts(bank) == {"train": 87 * 2, "unseen_parameter": 87, "unseen_structure": 3 * 6}
    assert all(parse(t) is not None for t in bank.text) and bank.horizon.max() <= 60
    assert (repo.path / "mlflow.db").exists()


def test_bad_params_fail_with_one_message_and_write_nothing(tiny_repo):
    tiny_repo.set_param("formulas.min_window", 0)
    failed = tiny_repo.dvc("repro", "formulas", check=False)
    assert failed.returncode != 0 and not ran(failed) - {"formulas"}
    assert "formulas.min_window: Input should be greater than or equal to 1" in failed.stderr + failed.stdout
    assert "Traceback" not in failed.stderr + failed.stdout
    assert not (tiny_repo.path / "artifacts/formulas/bank.parquet").exists()
