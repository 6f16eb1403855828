"""`lvla figure tasks`: figures drawn from the artifacts."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from lvla.commands import common
from lvla.errors import ParamsError


def _figure_tasks(args: argparse.Namespace) -> int:
    """The six-task figure of one warehouse from the scenes and crate artifacts."""
    from lvla.artifacts import read_table
    from lvla.crate.tables import TRAJECTORIES_SCHEMA
    from lvla.report.tasks_figure import warehouse_tasks_figure
    from lvla.scenes.tables import read_scenes

    scenes = read_scenes(Path(args.envs), Path(args.tasks))
    if args.env not in scenes.warehouses:
        raise ParamsError(f"--env {args.env}: no such warehouse; the scenes stage made {sorted(scenes.warehouses)}")
    table = read_table(Path(args.trajectories), TRAJECTORIES_SCHEMA, "crate")
    w = scenes.warehouses[args.env]
    out = warehouse_tasks_figure(w, scenes.tasks.values(), table, Path(args.out or f"tasks_env{args.env}.png"))
    shown = sum(e == args.env for e in table.column("env_id").to_pylist())
    centre = (np.asarray(w.workspace_lo) + np.asarray(w.workspace_hi)) / 2
    print(f"wrote {out} ({shown} demonstrations, room centre {centre.round(1).tolist()})")
    return 0


def add_parser(sub: argparse._SubParsersAction) -> None:
    figure = sub.add_parser("figure", help="figures from the artifacts").add_subparsers(dest="name", required=True)
    tasks = figure.add_parser("tasks", help="the six tasks of one warehouse with demonstrations (Figure 2)")
    tasks.add_argument("--env", type=int, default=0)
    for name, default in common.ARTIFACT_DEFAULTS.items():
        tasks.add_argument(f"--{name}", default=default, help=f"the {name} artifact (default: dvc.yaml's)")
    tasks.add_argument(
        "--out", help="PNG path (default tasks_env<N>.png; the report stage writes reports/figures/tasks.png)"
    )
    tasks.set_defaults(func=_figure_tasks)
