"""`lvla timings`: per-stage wall times of the latest MLflow runs (`make repro` writes reports/timings.md)."""

from __future__ import annotations

import argparse
from pathlib import Path

from lvla import config


def _timings(args: argparse.Namespace) -> int:
    """Per-stage wall times of the latest MLflow runs, as a Markdown table."""
    from lvla.report.timings import latest_stage_times, write_timings

    params = config.load(Path(args.params))
    rows = latest_stage_times(params.tracking.uri, params.tracking.experiment, Path.cwd())
    out = write_timings(rows, Path(args.out))
    print(f"wrote {out}: {len(rows)} stages, {sum(r[1] for r in rows):.0f} s in all")
    return 0


def add_parser(sub: argparse._SubParsersAction) -> None:
    timings = sub.add_parser("timings", help="per-stage wall times of the latest MLflow runs (reports/timings.md)")
    timings.add_argument("--params", default="params.yaml")
    timings.add_argument("--out", default="reports/timings.md")
    timings.set_defaults(func=_timings)
