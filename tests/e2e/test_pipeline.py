"""The whole chain on the tiny profile through `dvc repro`: every table and figure, valid metrics, caching that
follows params and code exactly, byte-reproducible checkpoints."""

from __future__ import annotations

import json

import pandas as pd
import pytest
import yaml

from tests.e2e.conftest import ran
from tests.stage_deps import closure, stage_scripts

pytestmark = pytest.mark.e2e
TABLES = (
    "table1_main",
    "table_safety",
    "ablation_encoder_init",
    "ablation_text_prompt",
    "ablation_conditioning_location",
    "table_dataset",
)
FIGURES = ("tasks", "ablations", "rho_histograms", "rollouts")
RATES = ("stl_sat", "nl_task", "collision", "safe")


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


def _methods(repo) -> list[str]:
    return list(repo.params()["train"]["methods"])


def _stages(group: str, methods: list[str]) -> set[str]:
    return {f"{group}@{m}" for m in methods}


def test_the_whole_chain_writes_every_table_and_figure(pipeline):
    repo, first = pipeline
    methods = _methods(repo)
    assert {"report", *_stages("train", methods), *_stages("eval", methods)} <= ran(first)
    root = repo.path
    entries = pd.read_parquet(root / "artifacts/curate/eval_entries.parquet")
    for method in methods:
        rollouts = pd.read_parquet(root / f"artifacts/eval/{method}/rollouts.parquet")
        assert len(rollouts) == sum(len(s) for s in entries.initial_states)  # every entry x initial state
        assert {len(t) for t in rollouts.trajectory} == {repo.params()["monitor"]["episode_steps"]}
        metrics = json.loads((root / f"reports/metrics/{method}.json").read_text())
        _check_metrics(metrics, rollouts)
        swapped = pd.read_parquet(root / f"artifacts/eval/{method}/swapped.parquet")
        assert swapped[["entry_id", "start", "seed"]].equals(rollouts[["entry_id", "start", "seed"]])
        if repo.params()["train"]["methods"][method]["spec_input"] == "none":  # STL-blind: the control, gap 0
            assert swapped.rho.equals(rollouts.rho)
            assert all(m["conditioning_gap"]["difference"] == 0.0 for m in metrics.values())
    for table in TABLES:
        for suffix in ("", "_vs_paper"):
            for ext in ("md", "tex", "csv"):
                assert (root / f"reports/tables/{table}{suffix}.{ext}").stat().st_size > 0
    for figure in FIGURES:
        assert (root / f"reports/figures/{figure}.png").stat().st_size > 10_000
    readme = (root / "reports/README.md").read_text()
    assert "Our run reproduces" in readme and "(tables/table1_main.md)" in readme
    paired = json.loads((root / "reports/paired_comparisons.json").read_text())
    assert set(paired) == {f"{a}_vs_{b}" for a, b in repo.params()["report"]["comparisons"]}
    for d in paired["logic_vla_vs_base"].values():
        assert -100.0 <= d["ci"][0] <= d["difference"] <= d["ci"][1] <= 100.0
        assert 0.0 < d["mcnemar_p"] <= 1.0 and d["a_only"] + d["b_only"] <= d["pairs"]
    assert "Does the policy read the formula?" in readme and (root / "reports/tables/conditioning.md").is_file()
    assert "## Targets" in readme and "checks met." in readme
    assert "Does erratic flight buy satisfaction?" in readme and (root / "reports/tables/flight.md").is_file()


def test_dvc_plots_draws_every_method_s_rates_and_every_training_curve(pipeline):
    repo, _ = pipeline
    shown = json.loads(repo.dvc("plots", "show", "--json").stdout)
    assert not shown.get("errors"), shown.get("errors")
    methods = _methods(repo)
    curves = {f"reports/plots/train/{m}.csv" for m in methods}
    assert curves <= set(shown["data"]), sorted(shown["data"])
    for method in methods:  # one row per logged step, the last the final step
        history = pd.read_csv(repo.path / f"reports/plots/train/{method}.csv")
        steps = repo.params()["train"]["methods"][method]["steps"]
        assert history.columns[0] == "step" and {"loss", "flow_matching_loss", "lr"} <= set(history.columns)
        assert history.step.is_monotonic_increasing and history.step.iloc[-1] == steps
    rates = pd.read_csv(repo.path / "reports/plots/rates.csv")
    assert len(rates) == 3 * len(methods) and set(rates.split) == {"Seen", "Unseen Parameter", "Unseen Structure"}
    for title in ("STL Sat (%)", "NL task (%)", "Collisions (%)"):
        (plot,) = shown["data"][f"{title} per method and split"]
        assert len(plot["content"]["data"]["values"]) == len(rates)


def test_a_method_depends_on_the_curate_stage_only_through_the_data_it_trains_on(pipeline):
    lock = yaml.safe_load((pipeline[0].path / "dvc.lock").read_text())["stages"]
    curated = {out["path"] for out in lock["curate"]["outs"]}
    for method, spec in pipeline[0].params()["train"]["methods"].items():
        deps = {dep["path"] for dep in lock[f"train@{method}"]["deps"]}
        wanted = {spec["data_artifact"]} & curated  # D⁺ or P; nothing for the base, trained on D
        assert deps & curated == wanted, method  # a curate setting never retrains the base


def test_a_second_repro_does_nothing(pipeline):
    assert not ran(pipeline[0].dvc("repro"))


def test_an_eval_param_stales_exactly_every_eval_and_the_report(ran_repo):
    ran_repo.set_param("eval.confidence", 0.9)
    assert ran_repo.stale() == _stages("eval", _methods(ran_repo)) | {"report"}


def test_an_ipo_param_stales_exactly_the_ipo_stages(ran_repo):
    ipo = [m for m, spec in ran_repo.params()["train"]["methods"].items() if spec["objective"] == "ipo"]
    ran_repo.set_param("train.objectives.ipo.beta", 7.0)
    assert ran_repo.stale() == _stages("train", ipo)  # their dependants rerun once their checkpoints change
    ran_repo.set_param("train.objectives.smooth.beta", 3.0)
    assert ran_repo.stale() == _stages("train", ipo) | {"train@smooth_1x", "train@smooth_2x"}


def test_a_method_optim_override_stales_that_method_only(ran_repo):
    ran_repo.set_param("train.methods.stl_sft.optim", {"lr": 1e-4})
    # logic_vla and eval@stl_sft follow once its checkpoint changes; the report reads the method list from
    # train.methods (DVC tracks a params section, not its keys), a few seconds
    assert ran_repo.stale() == {"train@stl_sft", "report"}


def test_a_stage_2_objective_override_stales_that_method_only(ran_repo):
    ran_repo.set_param("train.methods.logic_vla.optim", {"beta": 5.0, "anchor_weight": 2.0})
    assert ran_repo.stale() == {"train@logic_vla", "report"}  # the other IPO methods keep train.objectives.ipo


def test_a_code_change_stales_every_stage_that_imports_it_and_no_other(ran_repo):
    seeds = ran_repo.path / "src/lvla/seeds.py"
    seeds.write_text(seeds.read_text() + "\n# a changed line\n")
    methods = _methods(ran_repo)
    importing = set()
    for stage, (script, _) in stage_scripts().items():
        if "src/lvla/seeds.py" in closure(script):
            importing |= _stages(stage, methods) if stage in ("train", "eval") else {stage}
    assert importing and ran_repo.stale() == importing


def test_one_stage_reruns_alone_and_a_rerun_training_changes_no_byte(ran_repo):
    ran_repo.set_param("orchestration.runner", "processes")  # the tiny profile fans out on one thread
    ran_repo.set_param("orchestration.workers", 2)
    one = ran_repo.dvc("repro", "--single-item", "--force", "eval@logic_vla")
    assert ran(one) == {"eval@logic_vla"} and not ran_repo.stale()  # the same rollouts from two worker processes
    again = ran_repo.dvc("repro", "--single-item", "--force", "train@stl_sft")
    assert ran(again) == {"train@stl_sft"}
    assert not ran_repo.stale()  # the same checkpoint bytes: eval@stl_sft, logic_vla and the rest stay cached
    changed = ran_repo.run("git", "status", "--porcelain").stdout.splitlines()
    assert changed == [" M params.yaml"]  # no tracked metrics file changed


def test_timings_are_written_from_the_mlflow_runs(ran_repo):
    timings = ran_repo.run("lvla", "timings")
    assert "stages" in timings.stdout and (ran_repo.path / "reports/timings.md").is_file()
