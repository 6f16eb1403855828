"""`lvla sweep` and `lvla seeds`: tables of DVC experiments and training-seed replicas."""

from __future__ import annotations

import argparse
from pathlib import Path

from lvla.errors import LvlaError


def _committed_json(rev: str, path: str) -> dict | None:
    """``path`` as committed at ``rev`` (an experiment's commit), or None where git has no such file."""
    import json
    import subprocess

    shown = subprocess.run(["git", "show", f"{rev}:{path}"], capture_output=True, text=True)
    return json.loads(shown.stdout) if shown.returncode == 0 else None


def _show(text: str, out: str | None) -> int:
    """Print the Markdown, and write it to ``out`` too when one is given."""
    from lvla.artifacts import atomic_path

    print(text, end="")
    if out:
        with atomic_path(Path(out)) as tmp:
            tmp.write_text(text)
    return 0


def _sweep(args: argparse.Namespace) -> int:
    """A method's sweep table (Seen only) from `dvc exp show --json` (run here unless ``--json`` names its output)."""
    import json
    import subprocess

    from lvla.report.sweep import rows_from_experiments, sweep_markdown

    if args.json:
        text = Path(args.json).read_text()
    else:
        text = subprocess.run(["dvc", "exp", "show", "--json"], check=True, capture_output=True, text=True).stdout
    rows = rows_from_experiments(json.loads(text), args.method, _committed_json)
    if not rows:
        raise LvlaError(
            f"sweep: no finished experiment evaluated {args.method!r}; run `dvc exp run --queue -S …` "
            "and `dvc queue start`, then `dvc exp show` lists them"
        )
    table = sweep_markdown(rows)
    return _show(table, args.out)


def _seeds(args: argparse.Namespace) -> int:
    """Two methods and their training-seed replicas (profiles/seeds.yaml): rates per split, then the paired
    difference of the second minus the first, seed by seed."""
    from lvla.artifacts import read_json
    from lvla.report.seeds import paired_markdown, rates_markdown

    folder = Path(args.metrics)
    metrics = {f.stem: read_json(f, f"eval@{f.stem}") for f in sorted(folder.glob("*.json"))}
    missing = [m for m in (args.first, args.second) if m not in metrics]
    if missing:
        raise LvlaError(f"seeds: no {', '.join(f'{folder}/{m}.json' for m in missing)}; run `dvc repro` first")
    paired = read_json(Path(args.paired), "report")
    text = "\n".join(
        [
            f"**{args.first}**\n\n{rates_markdown(metrics, args.first)}",
            f"**{args.second}**\n\n{rates_markdown(metrics, args.second)}",
            f"**{args.second} − {args.first}, STL Sat (points)**\n\n"
            f"{paired_markdown(paired, args.second, args.first, list(metrics))}",
        ]
    )
    return _show(text, args.out)


def add_parser(sub: argparse._SubParsersAction) -> None:
    sweep = sub.add_parser("sweep", help="a method's sweep table on the Seen split from `dvc exp show --json`")
    sweep.add_argument("method", help="a key of train.methods, e.g. logic_vla")
    sweep.add_argument("--json", help="saved output of `dvc exp show --json` (default: run it here)")
    sweep.add_argument("--out", help="also write the Markdown table to this file")
    sweep.set_defaults(func=_sweep)

    seeds = sub.add_parser("seeds", help="two methods over their training-seed replicas (profiles/seeds.yaml)")
    seeds.add_argument("first", help="e.g. stl_sft")
    seeds.add_argument("second", help="e.g. logic_vla; the paired difference is second − first")
    seeds.add_argument("--metrics", default="reports/metrics", help="the eval summaries <method>.json")
    seeds.add_argument("--paired", default="reports/paired_comparisons.json")
    seeds.add_argument("--out", help="also write the Markdown to this file")
    seeds.set_defaults(func=_seeds)
