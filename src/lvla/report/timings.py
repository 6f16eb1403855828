"""Per-stage wall times from the MLflow runs: the latest finished run of every stage.

Not a pipeline stage: how long a run took is a record of this machine, not a result, so it must
not enter any cached artifact. ``make repro`` writes ``reports/timings.md`` after ``dvc repro``.
"""

from __future__ import annotations

from pathlib import Path

from lvla.artifacts import atomic_path
from lvla.tracking import COMMIT_TAG, STAGE_TAG, _resolve_uri


def latest_stage_times(uri: str, experiment: str, project_root: Path) -> list[tuple[str, float, str, str]]:
    """(stage, wall time s, start time UTC, git commit) of the latest FINISHED run of every stage."""
    from mlflow.tracking import MlflowClient

    client = MlflowClient(tracking_uri=_resolve_uri(uri, project_root))
    found = client.get_experiment_by_name(experiment)
    if found is None:
        return []
    runs = client.search_runs(
        [found.experiment_id], "attributes.status = 'FINISHED'", order_by=["start_time DESC"], max_results=5000
    )
    latest: dict[str, tuple[str, float, str, str]] = {}
    for run in runs:
        stage = run.data.tags.get(STAGE_TAG)
        if stage and stage not in latest and "wall_time_s" in run.data.metrics:
            import datetime as dt

            started = dt.datetime.fromtimestamp(run.info.start_time / 1000, dt.UTC).strftime("%Y-%m-%d %H:%M")
            latest[stage] = (stage, run.data.metrics["wall_time_s"], started, run.data.tags.get(COMMIT_TAG, "")[:12])
    return sorted(latest.values(), key=lambda r: r[2])


def machine() -> str:
    """This machine in words: CPU model, logical CPUs, and the vector extensions that decide torch's speed."""
    import os
    import platform

    model, flags = platform.processor() or platform.machine(), set()
    cpuinfo = Path("/proc/cpuinfo")
    if cpuinfo.is_file():
        for line in cpuinfo.read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() == "model name":
                model = value.strip()
            elif key.strip() == "flags":
                flags = set(value.split())
            if model and flags:
                break
    vector = [
        name for name, flag in (("AVX2", "avx2"), ("AVX-512", "avx512f"), ("AMX-BF16", "amx_bf16")) if flag in flags
    ]
    return f"{model}, {os.cpu_count()} logical CPUs, {' + '.join(vector) or 'no AVX2'}"


def write_timings(rows: list[tuple[str, float, str, str]], path: Path, where: str | None = None) -> Path:
    """The Markdown table of ``rows``, headed by the machine they ran on (``where``; default: this one)."""
    total = sum(r[1] for r in rows)
    lines = [
        "# Per-stage wall times",
        "",
        "The latest finished MLflow run of every stage (`lvla timings`), on "
        f"{where or machine()} (the machine `lvla timings` ran on: run it where `dvc repro` ran).",
        "",
        "| stage | wall time (s) | started (UTC) | git commit |",
        "|---|---|---|---|",
    ]
    lines += [f"| {s} | {t:.1f} | {when} | `{c}` |" for s, t, when, c in rows]
    lines += ["", f"Total: {total:.0f} s ({total / 60:.1f} min) over {len(rows)} stages.", ""]
    with atomic_path(path) as tmp:
        tmp.write_text("\n".join(lines))
    return Path(path)
