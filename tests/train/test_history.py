"""The learning-curve CSV a training stage writes for `dvc plots`."""

from __future__ import annotations

import pandas as pd
import pytest

from lvla.train.history import write_history


def test_the_history_is_step_first_then_the_logged_values_by_name(tmp_path):
    rows = [{"step": 10, "lr": 1e-3, "loss": 0.5}, {"step": 20, "lr": 5e-4, "loss": 0.25}]
    path = write_history(rows, tmp_path / "plots" / "base.csv")
    assert path.read_text().splitlines() == ["step,loss,lr", "10,0.5,0.001", "20,0.25,0.0005"]
    assert pd.read_csv(path)["loss"].tolist() == [0.5, 0.25]
    assert [p.name for p in path.parent.iterdir()] == ["base.csv"]  # no temporary file left beside it


def test_an_empty_history_is_refused_and_writes_nothing(tmp_path):
    with pytest.raises(ValueError, match="no logged steps"):
        write_history([], tmp_path / "base.csv")
    assert not list(tmp_path.iterdir())
