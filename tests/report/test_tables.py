"""Report tables, the verdict and the figures on synthetic metrics with known values."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from lvla.report import figures
from lvla.report.summary import finding_logic_vla, finding_smooth, verdict
from lvla.report.tables import (
    ABLATIONS,
    MAIN_METHODS,
    SPLITS,
    ablation_tables,
    dataset_table,
    main_table,
    safety_table,
    write_table,
)

PAPER = json.loads((Path(__file__).parents[2] / "paper" / "results.json").read_text())
METHODS = [*MAIN_METHODS, *{m for _, _, rows in ABLATIONS for m in rows.values()}]


def _metrics(sat: dict[str, float] | None = None, task: dict[str, float] | None = None) -> dict:
    sat, task = sat or {}, task or {}
    return {
        m: {
            s: {
                "stl_sat": sat.get(m, 50.0),
                "nl_task": task.get(m, 80.0),
                "rho_mean": 0.1,
                "rho_std": 1.0,
                "rho_min": -2.0,
                "collision": 10.0,
                "safe": 70.0,
            }
            for s in SPLITS
        }
        for m in METHODS
    }


def test_main_table_side_by_side_difference():
    table = main_table(_metrics({"logic_vla": 90.0}), PAPER)
    assert table.ours.shape == (15, 5)
    row = table.side_by_side.loc[("Seen", "Logic-VLA")]
    assert row[("STL Sat (%)", "ours")] == 90.0
    assert row[("STL Sat (%)", "paper")] == 82.0  # Table I, Seen, Logic-VLA
    assert row[("STL Sat (%)", "diff")] == pytest.approx(8.0)
    assert table.side_by_side.loc[("Unseen Structure", "Smooth 2×"), ("NL Task (%)", "paper")] == 42.0


def test_safety_and_ablation_tables_take_the_right_paper_rows():
    safety = safety_table(_metrics(), PAPER)
    assert safety.side_by_side.loc[("Seen", "π0.5 (base)"), ("Collision (%)", "paper")] == 15.8
    encoder, prompt, location = ablation_tables(_metrics({"sft_random_encoder": 40.0}), PAPER)
    assert encoder.ours.loc[("Seen", "random (sft_random_encoder)"), "STL Sat (%)"] == 40.0
    assert encoder.side_by_side.loc[("Seen", "random (sft_random_encoder)"), ("STL Sat (%)", "paper")] == 46.7
    assert (
        prompt.side_by_side.loc[("Unseen Parameter", "text_prompt (prompt_logic_vla)"), ("NL Task (%)", "paper")]
        == 89.7
    )
    assert location.ours.index.get_level_values("split").unique().tolist() == ["Seen", "Unseen Parameter"]


def test_missing_method_names_the_stage_to_run():
    metrics = _metrics()
    del metrics["smooth_2x"]
    with pytest.raises(KeyError, match=r"dvc repro eval@smooth_2x"):
        main_table(metrics, PAPER)


def test_dataset_table_and_files(tmp_path):
    table = dataset_table({"trajectories_D": 1104, "environments": 10, "eval_entries_seen": 12}, PAPER)
    assert table.side_by_side.loc["trajectories_D", ("count", "paper")] == 3000
    assert table.side_by_side.loc["eval_entries_seen", ("count", "diff")] == 12 - 60
    written = write_table(table, tmp_path)
    assert sorted(p.name for p in written) == sorted(
        f"table_dataset{s}.{e}" for s in ("", "_vs_paper") for e in ("md", "tex", "csv")
    )
    assert "| trajectories_D | 1104.00 | 3000.00 | -1896.00 |" in (tmp_path / "table_dataset_vs_paper.md").read_text()
    tex = (tmp_path / "table_dataset.tex").read_text()
    assert r"\begin{tabular}" in tex and r"eval\_entries\_seen" in tex
    back = pd.read_csv(tmp_path / "table_dataset_vs_paper.csv")
    assert back.columns.tolist() == ["quantity", "count ours", "count paper", "count diff"]


def test_verdict_follows_the_numbers():
    paper_like = _metrics(
        {"base": 40, "stl_sft": 60, "smooth_1x": 70, "smooth_2x": 75, "logic_vla": 80},
        {"base": 90, "stl_sft": 88, "smooth_1x": 70, "smooth_2x": 45, "logic_vla": 88},
    )
    assert finding_logic_vla(paper_like)[0] and finding_smooth(paper_like)[0]
    assert verdict(paper_like).startswith("Our run reproduces both")
    worse = _metrics(
        {"base": 40, "stl_sft": 60, "smooth_1x": 70, "smooth_2x": 85, "logic_vla": 80},
        {"base": 90, "stl_sft": 88, "smooth_1x": 70, "smooth_2x": 45, "logic_vla": 70},
    )
    holds, text = finding_logic_vla(worse)
    assert not holds and "highest is Smooth 2× at 85.0%" in text
    assert verdict(worse).startswith("Our run reproduces one")


def test_the_smooth_finding_needs_the_whole_chain_in_order():
    sat = {"base": 40, "stl_sft": 60, "smooth_1x": 62, "smooth_2x": 75, "logic_vla": 80}
    ordered = _metrics(sat, {"base": 90, "stl_sft": 80, "smooth_1x": 80, "smooth_2x": 50, "logic_vla": 88})
    assert finding_smooth(ordered)[0]  # ties along the chain still count as ordered
    # Smooth 1x completing more tasks than STL-SFT breaks the chain, though 2x trades against STL-SFT
    broken = _metrics(sat, {"base": 90, "stl_sft": 70, "smooth_1x": 78, "smooth_2x": 50, "logic_vla": 88})
    holds, text = finding_smooth(broken)
    assert not holds and "NL task 70.0 → 78.0 → 50.0%" in text
    lower_sat = _metrics(
        sat | {"smooth_1x": 55}, {"base": 90, "stl_sft": 80, "smooth_1x": 70, "smooth_2x": 50, "logic_vla": 88}
    )
    assert not finding_smooth(lower_sat)[0]


def test_figures_are_written(tmp_path):
    rng = np.random.default_rng(0)
    rollouts = {m: pd.DataFrame({"split": np.repeat(SPLITS, 10), "rho": rng.normal(size=30)}) for m in METHODS[:3]}
    assert figures.rho_histograms(rollouts, tmp_path / "h.png").stat().st_size > 10_000
    assert figures.ablation_bars(_metrics(), PAPER, tmp_path / "a.png").stat().st_size > 10_000


def test_verdict_warns_when_base_task_success_is_near_zero():
    low = _metrics(task={m: 2.0 for m in METHODS})
    assert "Caveat: the base policy completes the NL task in under 20%" in verdict(low)
    assert "Caveat" not in verdict(_metrics())
