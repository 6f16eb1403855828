"""The long table of every method's rates per split that `dvc plots` draws."""

from __future__ import annotations

import pandas as pd

from lvla.report.rates import rates_frame, write_rates


def _split(sat: float, task: float, collision: float) -> dict[str, float]:
    return {"stl_sat": sat, "nl_task": task, "collision": collision, "rollouts": 72}


def test_one_row_per_method_and_evaluated_split_under_the_paper_s_names(tmp_path):
    metrics = {
        "logic_vla": {"unseen_structure": _split(50.0, 25.0, 12.5), "seen": _split(62.5, 37.5, 0.0)},
        "prompt_sft": {"seen": _split(40.0, 20.0, 5.0)},
    }
    frame = rates_frame(metrics)
    assert frame.to_dict("records") == [  # splits in the paper's order, methods in the order given
        {"method": "Logic-VLA", "split": "Seen", "stl_sat": 62.5, "nl_task": 37.5, "collision": 0.0},
        {"method": "Logic-VLA", "split": "Unseen Structure", "stl_sat": 50.0, "nl_task": 25.0, "collision": 12.5},
        {"method": "STL-SFT, text prompt", "split": "Seen", "stl_sat": 40.0, "nl_task": 20.0, "collision": 5.0},
    ]
    path = write_rates(frame, tmp_path / "rates.csv")
    assert path.read_text().splitlines()[:2] == [
        "method,split,stl_sat,nl_task,collision",
        "Logic-VLA,Seen,62.5000,37.5000,0.0000",
    ]
    pd.testing.assert_frame_equal(pd.read_csv(path), frame)
