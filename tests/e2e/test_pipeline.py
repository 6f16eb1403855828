"""The whole chain on the tiny profile through `dvc repro`: every table and figure, valid metrics, caching."""

from __future__ import annotations

import json
import re

import pandas as pd
import pytest

pytestmark = pytest.mark.e2e
TABLES = ("table1_main", "table_safety", "ablation_encoder_init", "ablation_text_prompt",
          "ablation_conditioning_location", "table_dataset")  # fmt: skip
FIGURES = ("tasks", "ablations", "rho_histograms", "rollouts")
RATES = ("stl_sat", "nl_task", "collision", "safe")


def _stages_run(proc) -> set[str]:
    return set(re.findall(r"Running stage '([^']+)'", proc.stdout))


def _check_metrics(metrics: dict, rollouts: pd.DataFrame) -> None:
    assert set(metrics) == set(rollouts.split)
    for split, m in metrics.items():
        rows = rollouts[rollouts.split == split]
        assert m["rollouts"] == len(rows) > 0
        for rate in RATES:
            lo, hi = m[f"{rate}_ci"]
            assert 0.0 <= lo <= m[rate] <= hi <= 100.0
            assert m[rate] == pytest.approx(100 * rows[rate].mean())
        assert m["rho_min"] <= m["rho_mean"] and m["rho_std"] >= 0.0
    assert (rollouts.stl_sat == (rollouts.rho >= 0)).all()
    assert (rollouts.safe == (rollouts.nl_task & ~rollouts.collision)).all()


def test_the_whole_pipeline_then_caching_and_selective_reruns(tiny_repo):
    first = tiny_repo.dvc("repro")
    assert {"report", "eval@logic_vla", "eval@base"} <= _stages_run(first)
    root = tiny_repo.path
    methods = [p.stem for p in (root / "artifacts/models").glob("*.pt") if p.stem != "stl_encoder"]
    assert len(methods) == 10
    entries = pd.read_parquet(root / "artifacts/curate/eval_entries.parquet")
    for method in methods:
        rollouts = pd.read_parquet(root / f"artifacts/eval/{method}/rollouts.parquet")
        assert len(rollouts) == sum(len(s) for s in entries.initial_states)  # every entry x initial state
        assert {len(t) for t in rollouts.trajectory} == {301}  # monitor.episode_steps samples
        _check_metrics(json.loads((root / f"reports/metrics/{method}.json").read_text()), rollouts)
    for table in TABLES:
        for suffix in ("", "_vs_paper"):
            for ext in ("md", "tex", "csv"):
                assert (root / f"reports/tables/{table}{suffix}.{ext}").stat().st_size > 0
    for figure in FIGURES:
        assert (root / f"reports/figures/{figure}.png").stat().st_size > 10_000
    readme = (root / "reports/README.md").read_text()
    assert "Our run reproduces" in readme and "tables/table1_main.md" in readme
    paired = json.loads((root / "reports/paired_comparisons.json").read_text())
    for d in paired["logic_vla_vs_base"].values():
        assert -100.0 <= d["ci"][0] <= d["difference"] <= d["ci"][1] <= 100.0

    assert not _stages_run(tiny_repo.dvc("repro"))  # everything cached

    tiny_repo.set_param("eval.confidence", 0.9)
    stale = set(re.findall(r"^(\S+):\s*$", tiny_repo.dvc("status").stdout, flags=re.M))
    assert stale == {f"eval@{m}" for m in methods} | {"report"}

    one = tiny_repo.dvc("repro", "--single-item", "--force", "eval@logic_vla")
    assert _stages_run(one) == {"eval@logic_vla"}
    timings = tiny_repo.run("lvla", "timings")
    assert "stages" in timings.stdout and (root / "reports/timings.md").is_file()
