"""Stage `report`: the paper's tables and figures from the evaluation, ours beside the paper's printed numbers."""

from __future__ import annotations

from types import SimpleNamespace

from _common import run_stage

from lvla import config
from lvla.artifacts import read_json, read_parquet, read_table, write_json
from lvla.crate.tables import TRAJECTORIES_SCHEMA
from lvla.curate.tables import ENTRIES_SCHEMA
from lvla.errors import ArtifactError
from lvla.evaluate.metrics import summarize, summary_seed
from lvla.evaluate.tables import ROLLOUTS_SCHEMA, rollouts_path, swapped_path
from lvla.report import figures
from lvla.report.conditioning import conditioning_frame, write_conditioning
from lvla.report.flight import flight_frame, write_flight
from lvla.report.rates import rates_frame, write_rates
from lvla.report.readme import report_readme
from lvla.report.summary import dataset_counts, paired_comparisons
from lvla.report.tables import (
    MAIN_METHODS,
    SPLITS,
    ablation_tables,
    dataset_table,
    main_table,
    safety_table,
    write_table,
)
from lvla.report.tasks_figure import warehouse_tasks_figure
from lvla.scenes.tables import read_scenes
from lvla.stl.tables import BANK_SCHEMA
from lvla.tracking import Tracker

PATHS = (
    "paper",
    "eval",
    "entries",
    "stats",
    "trajectories",
    "bank",
    "envs",
    "tasks",
    "tables",
    "figures",
    "readme",
    "paired",
    "rates",
)


def report(params: config.Params, tracker: Tracker, io: SimpleNamespace) -> str:
    if not io.paper.is_file():
        raise ArtifactError(
            f"missing {io.paper}: the paper's printed numbers are part of the repository; restore it "
            f"with `git checkout -- {io.paper}`"
        )
    paper, methods, e = read_json(io.paper, "the repository (git checkout)"), list(params.train.methods), params.eval
    rollouts = {m: read_parquet(rollouts_path(io.eval, m), ROLLOUTS_SCHEMA, f"eval@{m}") for m in methods}
    swapped = {m: read_parquet(swapped_path(io.eval, m), ROLLOUTS_SCHEMA, f"eval@{m}") for m in methods}
    # The summaries eval@<method> writes, recomputed from its rollouts with the same seed: one source of truth.
    metrics = {
        m: summarize(r, summary_seed(params.seed), e.bootstrap_resamples, e.confidence) for m, r in rollouts.items()
    }
    entries = read_table(io.entries, ENTRIES_SCHEMA, "curate").to_pandas()
    bank = read_table(io.bank, BANK_SCHEMA, "formulas").to_pandas()
    trajectories = read_table(io.trajectories, TRAJECTORIES_SCHEMA, "crate")
    counts = dataset_counts(entries, bank, trajectories, read_json(io.stats, "curate")["ours"])
    try:
        tables = [
            main_table(metrics, paper),
            safety_table(metrics, paper),
            *ablation_tables(metrics, paper),
            dataset_table(counts, paper),
        ]
    except KeyError as err:
        raise ArtifactError(f"report: {err.args[0]}") from None
    written = [p for t in tables for p in write_table(t, io.tables)]
    cond = conditioning_frame(rollouts, swapped, summary_seed(params.seed), e.bootstrap_resamples, e.confidence)
    written += write_conditioning(cond, io.tables)
    flight = flight_frame(rollouts)
    written += write_flight(flight, io.tables)
    written.append(write_rates(rates_frame(metrics), io.rates))  # every method and split, for `dvc plots`
    paired = paired_comparisons(
        rollouts,
        params.report.comparisons,
        params.seed,
        e.bootstrap_resamples,
        e.confidence,
        params.report.selection_entries,
    )
    write_json(paired, io.paired)
    scenes, texts = read_scenes(io.envs, io.tasks), dict(zip(bank.formula_id, bank.text, strict=True))
    examples = figures.rollout_examples(
        entries, rollouts, scenes, texts, params.report.example_methods, params.report.rollout_examples
    )
    first = scenes.warehouses[min(scenes.warehouses)]
    pictures = [
        warehouse_tasks_figure(first, scenes.tasks.values(), trajectories, io.figures / "tasks.png"),
        figures.ablation_bars(metrics, paper, io.figures / "ablations.png"),
        figures.rho_histograms(rollouts, io.figures / "rho_histograms.png"),
        figures.rollouts_figure(examples, io.figures / "rollouts.png"),
    ]
    report_readme(
        io.readme,
        tables,
        io.tables,
        metrics,
        paired,
        cond,
        flight,
        pictures,
        e.confidence,
        params.report.selection_entries,
    )
    tracker.log_metrics({f"{k}/{s}": v["difference"] for k, per in paired.items() for s, v in per.items()})
    for path in [*written, *pictures, io.readme]:
        tracker.log_artifact(path)
    lv = metrics["logic_vla"]
    sat = ", ".join(f"{s} {lv[s]['stl_sat']:.1f}%" for s in SPLITS if s in lv)
    return (
        f"{len(tables)} tables, {len(pictures)} figures; Logic-VLA STL sat {sat} ({len(MAIN_METHODS)} compared methods)"
    )


if __name__ == "__main__":
    run_stage("report", report, paths=PATHS)
