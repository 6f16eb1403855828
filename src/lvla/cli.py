"""The `lvla` command: params checks, profiles, benchmarks."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from lvla import config
from lvla.errors import LvlaError, ParamsError

# Where `dvc repro` puts the artifacts the commands read (dvc.yaml's vars; tests/test_cli.py checks them).
ARTIFACT_DEFAULTS = {"envs": "artifacts/scenes/envs.parquet", "tasks": "artifacts/scenes/tasks.parquet",
                     "trajectories": "artifacts/crate/trajectories.parquet"}  # fmt: skip


def _params_check(args: argparse.Namespace) -> int:
    base = Path(args.base)
    target = Path(args.file) if args.file else base
    overlay = None if target.resolve() == base.resolve() else target
    params = config.load(base, overlay)
    shown = f"{base} + {overlay}" if overlay else str(base)
    print(f"{shown}: valid ({len(type(params).model_fields)} sections)")
    return 0


def _params_apply(args: argparse.Namespace) -> int:
    """Merge a profile onto the base file and write the result over it (validated first)."""
    from lvla.artifacts import atomic_path

    base, overlay = Path(args.base), Path(args.profile)
    merged = config.merge(config.read_yaml(base) or {}, config.read_yaml(overlay) or {})
    params = config.validate(merged, f"{base} + {overlay}")
    header = f"# {base} with profile {overlay} applied by `lvla params apply` (validated).\n"
    with atomic_path(base) as tmp:
        tmp.write_text(header + config.dump(params))
    print(f"{base}: profile {overlay} applied")
    return 0


def _bench_stl(args: argparse.Namespace) -> int:
    from lvla.bench.stl import TARGET_RATIO, report, run_stl_bench
    from lvla.stl.bank import BankConfig, build_bank

    params = config.load(args.params)
    bank = build_bank(BankConfig.from_params(params.formulas, params.stl.signals), params.seed)  # the stage's bank
    workspace = [params.formulas.thresholds[s] for s in params.stl.signals]
    result = run_stl_bench(
        list(bank.text), params.stl.signals, workspace, args.formulas, args.trajectories, args.steps, args.scale
    )
    print(report(result, min(args.formulas, len(bank)), args.trajectories, args.steps))
    return 0 if result.identical and result.ratio >= TARGET_RATIO else 1


def _scene_instances(params: config.Params) -> list:
    """The CRATE instances of the warehouses and tasks the scenes stage builds from ``params``."""
    from lvla.crate.generate import instance_for
    from lvla.scenes.tasks import make_tasks
    from lvla.seeds import rng_for

    out = []
    for w in _scene_warehouses(params):
        out += [instance_for(w, t) for t in make_tasks(w, rng_for(params.seed, "scenes", "tasks", w.env_id))]
    return out


def _bench_crate(args: argparse.Namespace) -> int:
    from lvla.bench.crate import TARGET_REUSE, TARGET_SCALE_S, bench_reuse, bench_scale, report_reuse, report_scale
    from lvla.crate.plan import CrateConfig

    params = config.load(args.params, args.profile)
    spec = CrateConfig.from_params(params.crate, params.rate_hz)
    instances = _scene_instances(params)
    reuse = bench_reuse(instances[: args.reuse_instances], spec, args.draws, params.seed)
    print(report_reuse(reuse, args.draws))
    ok = reuse.ratio >= TARGET_REUSE
    if not args.skip_scale:
        o = params.orchestration
        seconds, n_traj, totals = bench_scale(instances, spec, params.seed, runner=o.runner, workers=o.workers,
                                              dask_address=o.dask_address)  # fmt: skip
        print(report_scale(seconds, n_traj, len(instances), totals, o.workers))
        ok = ok and seconds <= TARGET_SCALE_S
    return 0 if ok else 1


def _bench_render(args: argparse.Namespace) -> int:
    from lvla.bench.render import TARGET_SCALING, camera_fps, closed_loop_steps, stage_throughput
    from lvla.crate.generate import generate
    from lvla.crate.plan import CrateConfig
    from lvla.sim.frames import Shard
    from lvla.sim.model import complete_mjcf
    from lvla.sim.simulator import SimConfig

    params = config.load(args.params)
    res, instances = params.render.resolution, _scene_instances(params)[: args.instances]
    warehouses = _scene_warehouses(params)
    xml = {w.env_id: complete_mjcf(w) for w in warehouses}
    fps = camera_fps(xml[0], res)
    print(f"render bench at {res} px, one process: " + ", ".join(f"{c} {v:,.0f} fps" for c, v in fps.items()))
    o = params.orchestration
    spec = CrateConfig.from_params(params.crate, params.rate_hz)
    trajectories, _ = generate(instances, spec, params.seed, runner=o.runner, workers=o.workers)
    size = params.render.shard_size
    shards = [
        Shard(i, Path(f"frames-{i:04d}.parquet"), tuple(range(k, k + len(part))), tuple(t.env_id for t in part),
              tuple(t.position for t in part), tuple(t.velocity for t in part), xml, res, params.render.stride,
              params.sim.heading_smoothing)
        for i, k in enumerate(range(0, len(trajectories), size))
        for part in [trajectories[k : k + size]]
    ]  # fmt: skip
    one, frames = stage_throughput(shards, 1)
    two, _ = stage_throughput(shards, 2)
    verdict = "met" if two / one >= TARGET_SCALING else "MISSED"
    print(f"render stage ({frames:,} frames, {len(trajectories)} trajectories): 1 worker {one:,.0f} frames/s, "
          f"2 workers {two:,.0f} frames/s, {two / one:.2f}x (target >= {TARGET_SCALING}x: {verdict})")  # fmt: skip
    starts = np.stack([trajectories[i % len(trajectories)].position[0] for i in range(100)])
    envs = {trajectories[i % len(trajectories)].env_id for i in range(100)}
    steps = closed_loop_steps(xml[min(envs)], starts, SimConfig.from_params(params.sim, params.rate_hz), res)
    print(f"closed-loop simulator: {steps:,.0f} steps/s for a batch of 100 rollouts, both cameras rendered per query")
    return 0 if two / one >= TARGET_SCALING else 1


def _bench_policy(args: argparse.Namespace) -> int:
    from lvla.bench.policy import bench_policy, report
    from lvla.models.policy import policy_config

    params = config.load(args.params)
    for spec in args.variants:
        cfg = policy_config(params.policy, params.encoder, params.render.resolution, len(params.stl.signals),
                            spec_input=spec)  # fmt: skip
        print(report(cfg, bench_policy(cfg, args.batch_size)))
    return 0


def _bench_noop(args: argparse.Namespace) -> int:
    from lvla.bench.noop import bench_noop

    try:
        times = bench_noop(args.repeats)
    except RuntimeError as err:
        print(err, file=sys.stderr)
        return 2
    print(f"dvc repro on an up-to-date pipeline: {', '.join(f'{t:.2f}' for t in times)} s "
          f"(best {min(times):.2f} s; target <= 3 s)")  # fmt: skip
    return 0


def _scene_warehouses(params: config.Params) -> list:
    from lvla.scenes.model import SceneConfig
    from lvla.scenes.warehouse import generate_warehouse
    from lvla.seeds import rng_for

    spec = SceneConfig.from_params(params.scenes)
    return [generate_warehouse(e, spec, rng_for(params.seed, "scenes", e)) for e in range(params.scenes.n_envs)]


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


def _timings(args: argparse.Namespace) -> int:
    """Per-stage wall times of the latest MLflow runs, as a Markdown table."""
    from lvla.report.timings import latest_stage_times, write_timings

    params = config.load(Path(args.params))
    rows = latest_stage_times(params.tracking.uri, params.tracking.experiment, Path.cwd())
    out = write_timings(rows, Path(args.out))
    print(f"wrote {out}: {len(rows)} stages, {sum(r[1] for r in rows):.0f} s in all")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="lvla", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)

    params = sub.add_parser("params", help="validate params files and apply profiles").add_subparsers(
        dest="action", required=True
    )
    check = params.add_parser("check", help="validate params.yaml, or a profile overlaid on it")
    check.add_argument("file", nargs="?", help="params file or profile overlay (default: the base file)")
    check.add_argument("--base", default="params.yaml")
    check.set_defaults(func=_params_check)
    apply = params.add_parser("apply", help="merge a profile into params.yaml (rewrites it)")
    apply.add_argument("profile", help="e.g. profiles/tiny.yaml")
    apply.add_argument("--base", default="params.yaml")
    apply.set_defaults(func=_params_apply)

    bench = sub.add_parser("bench", help="benchmarks").add_subparsers(dest="name", required=True)
    stl = bench.add_parser("stl", help="vectorized robustness vs rtamt on bank formulas")
    stl.add_argument("--params", default="params.yaml")
    stl.add_argument("--formulas", type=int, default=40, help="bank formulas timed against rtamt")
    stl.add_argument("--trajectories", type=int, default=100, help="trajectories timed against rtamt")
    stl.add_argument("--steps", type=int, default=300)
    stl.add_argument("--scale", type=int, default=1000, help="trajectories for the whole-bank throughput")
    stl.set_defaults(func=_bench_stl)
    crate = bench.add_parser("crate", help="QP factorization reuse, and the crate stage at the paper's scale")
    crate.add_argument("--params", default="params.yaml")
    crate.add_argument("--profile", default="profiles/paper.yaml", help="overlay giving the scale (default: paper)")
    crate.add_argument("--draws", type=int, default=30, help="draws per route timing in the reuse benchmark")
    crate.add_argument("--reuse-instances", type=int, default=6, help="instances whose routes the reuse bench uses")
    crate.add_argument("--skip-scale", action="store_true", help="only the reuse benchmark")
    crate.set_defaults(func=_bench_crate)
    render = bench.add_parser("render", help="camera fps, render-stage scaling, closed-loop steps/s")
    render.add_argument("--params", default="params.yaml")
    render.add_argument("--instances", type=int, default=18, help="(env, task) instances whose demos are rendered")
    render.set_defaults(func=_bench_render)
    policy = bench.add_parser("policy", help="policy size, training throughput, sampling latency")
    policy.add_argument("--params", default="params.yaml")
    policy.add_argument("--batch-size", type=int, default=32)
    policy.add_argument("--variants", nargs="+", default=["graph", "text", "none"], choices=["graph", "text", "none"])
    policy.set_defaults(func=_bench_policy)
    noop = bench.add_parser("noop", help="`dvc repro` on an up-to-date pipeline (run after `make repro`)")
    noop.add_argument("--repeats", type=int, default=3)
    noop.set_defaults(func=_bench_noop)

    figure = sub.add_parser("figure", help="figures from the artifacts").add_subparsers(dest="name", required=True)
    tasks = figure.add_parser("tasks", help="the six tasks of one warehouse with demonstrations (Figure 2)")
    tasks.add_argument("--env", type=int, default=0)
    for name, default in ARTIFACT_DEFAULTS.items():
        tasks.add_argument(f"--{name}", default=default, help=f"the {name} artifact (default: dvc.yaml's)")
    tasks.add_argument(
        "--out", help="PNG path (default tasks_env<N>.png; the report stage writes reports/figures/tasks.png)"
    )
    tasks.set_defaults(func=_figure_tasks)

    timings = sub.add_parser("timings", help="per-stage wall times of the latest MLflow runs (reports/timings.md)")
    timings.add_argument("--params", default="params.yaml")
    timings.add_argument("--out", default="reports/timings.md")
    timings.set_defaults(func=_timings)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except LvlaError as err:  # its message says what is wrong and how to fix it: no traceback
        print(err, file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
