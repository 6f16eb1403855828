"""The `lvla` command: params checks, profiles, benchmarks."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from lvla import config
from lvla.commands import demo
from lvla.errors import LvlaError, ParamsError

# Where `dvc repro` puts the artifacts the commands read (dvc.yaml's vars; tests/test_cli.py checks them).
ARTIFACT_DEFAULTS = {
    "envs": "artifacts/scenes/envs.parquet",
    "tasks": "artifacts/scenes/tasks.parquet",
    "trajectories": "artifacts/crate/trajectories.parquet",
}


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
    from lvla.bench.crate import TARGET_SCALE_S, bench_reuse, bench_scale, report_reuse, report_scale
    from lvla.crate.plan import CrateConfig

    params = config.load(args.params, args.profile)
    spec = CrateConfig.from_params(params.crate, params.rate_hz)
    instances = _scene_instances(params)
    reuse = bench_reuse(instances[: args.reuse_instances], spec, args.draws, params.seed)
    print(report_reuse(reuse, args.draws))
    if args.skip_scale:
        return 0
    o = params.orchestration
    seconds, n_traj, totals = bench_scale(
        instances, spec, params.seed, runner=o.runner, workers=o.workers, dask_address=o.dask_address
    )
    print(report_scale(seconds, n_traj, len(instances), totals, o.workers))
    return 0 if seconds <= TARGET_SCALE_S else 1


def _bench_render(args: argparse.Namespace) -> int:
    from lvla.bench.render import TARGET_SCALING, camera_fps, closed_loop_steps, stage_throughput
    from lvla.crate.generate import generate
    from lvla.crate.plan import CrateConfig
    from lvla.sim.frames import RenderConfig, make_shards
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
    shards = make_shards(
        Path("."),
        list(range(len(trajectories))),
        [t.env_id for t in trajectories],
        [t.position for t in trajectories],
        xml,
        RenderConfig.from_params(params),
    )
    one, frames = stage_throughput(shards, 1)
    two, _ = stage_throughput(shards, 2)
    verdict = "met" if two / one >= TARGET_SCALING else "MISSED"
    print(
        f"render stage ({frames:,} frames, {len(trajectories)} trajectories): 1 worker {one:,.0f} frames/s, "
        f"2 workers {two:,.0f} frames/s, {two / one:.2f}x (target >= {TARGET_SCALING}x: {verdict})"
    )
    starts = np.stack([trajectories[i % len(trajectories)].position[0] for i in range(100)])
    envs = {trajectories[i % len(trajectories)].env_id for i in range(100)}
    steps = closed_loop_steps(xml[min(envs)], starts, SimConfig.from_params(params.sim, params.rate_hz), res)
    print(f"closed-loop simulator: {steps:,.0f} steps/s for a batch of 100 rollouts, both cameras rendered per query")
    return 0 if two / one >= TARGET_SCALING else 1


def _bench_policy(args: argparse.Namespace) -> int:
    from dataclasses import replace

    from lvla.bench.policy import bench_policy, report
    from lvla.models.policy import PolicyConfig

    params = config.load(args.params)
    warehouse = _scene_warehouses(params)[0]
    base = PolicyConfig.from_params(
        params.policy, params.encoder.architecture, params.render.resolution, len(params.stl.signals)
    )
    for spec in args.variants:
        cfg = replace(base, spec_input=spec)
        print(report(cfg, bench_policy(cfg, warehouse, args.batch_size)))
    return 0


def _bench_profile(args: argparse.Namespace) -> int:
    from lvla.bench.profile import profile_step, report
    from lvla.models.policy import PolicyConfig

    params = config.load(args.params)
    cfg = PolicyConfig.from_params(
        params.policy, params.encoder.architecture, params.render.resolution, len(params.stl.signals)
    )
    print(report(cfg, profile_step(cfg, _scene_warehouses(params)[0], args.batch_size, args.steps)))
    return 0


def _bench_noop(args: argparse.Namespace) -> int:
    from lvla.bench.noop import bench_noop

    try:
        times = bench_noop(args.repeats)
    except RuntimeError as err:
        print(err, file=sys.stderr)
        return 2
    print(
        f"dvc repro on an up-to-date pipeline: {', '.join(f'{t:.2f}' for t in times)} s "
        f"(best {min(times):.2f} s; target <= 3 s)"
    )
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


def _committed_json(rev: str, path: str) -> dict | None:
    """``path`` as committed at ``rev`` (an experiment's commit), or None where git has no such file."""
    import json
    import subprocess

    shown = subprocess.run(["git", "show", f"{rev}:{path}"], capture_output=True, text=True)
    return json.loads(shown.stdout) if shown.returncode == 0 else None


def _sweep(args: argparse.Namespace) -> int:
    """A method's sweep table (Seen only) from `dvc exp show --json` (run here unless ``--json`` names its output)."""
    import json
    import subprocess

    from lvla.artifacts import atomic_path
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
    print(table, end="")
    if args.out:
        with atomic_path(Path(args.out)) as tmp:
            tmp.write_text(table)
    return 0


def _seeds(args: argparse.Namespace) -> int:
    """Two methods and their training-seed replicas (profiles/seeds.yaml): rates per split, then the paired
    difference of the second minus the first, seed by seed."""
    from lvla.artifacts import atomic_path, read_json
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
    print(text, end="")
    if args.out:
        with atomic_path(Path(args.out)) as tmp:
            tmp.write_text(text)
    return 0


# `lvla diagnose`: the artifacts it reads besides ARTIFACT_DEFAULTS, where dvc.yaml's vars.art puts them
# (tests/diagnose/test_cli.py checks them); a checkpoint is <models>/<method>.pt, snapshots <snapshots>/<method>/.
DIAGNOSE_DEFAULTS = {
    "entries": "artifacts/curate/eval_entries.parquet",
    "bank": "artifacts/formulas/bank.parquet",
    "mjcf": "artifacts/scenes/mjcf",
    "frames": "artifacts/render",
    "demos": "artifacts/curate/demos.parquet",
    "models": "artifacts/models",
    "snapshots": "artifacts/snapshots",
    "eval": "artifacts/eval",
}
SUPERVISION_PAIRS = "artifacts/curate/pairs.parquet"


def _diagnose(args: argparse.Namespace) -> int:
    """`lvla diagnose policy|curve <method>`: measurement only (lvla.diagnose.run)."""
    from lvla.diagnose.run import PARTS, DiagnosePaths, Options, diagnose_curve, diagnose_policy
    from lvla.diagnose.settings import parse_variants
    from lvla.evaluate.tables import rollouts_path

    params = config.load(args.params)
    if args.method not in params.train.methods:
        raise ParamsError(f"train.methods: no method {args.method!r}; known: {sorted(params.train.methods)}")
    paths = DiagnosePaths(
        Path(args.envs),
        Path(args.tasks),
        Path(args.trajectories),
        Path(args.entries),
        Path(args.bank),
        Path(args.mjcf),
        Path(args.frames),
        Path(args.demos),
        rollouts_path(Path(args.eval), args.method),
    )
    out = Path(args.out) if args.out else None
    if args.what == "policy":
        parts = tuple(p.strip() for p in args.parts.split(",") if p.strip())
        if not set(parts) <= set(PARTS):
            raise ParamsError(f"--parts: unknown {sorted(set(parts) - set(PARTS))}; choose from {', '.join(PARTS)}")
        checkpoint = Path(args.checkpoint) if args.checkpoint else Path(args.models) / f"{args.method}.pt"
        options = Options(
            parts,
            parse_variants(args.variants),
            args.n_entries,
            args.openloop_frames or None,
            args.per_task,
            args.split,
        )
        diagnose_policy(args.method, checkpoint, paths, params, options, out)
        return 0
    from lvla.errors import ArtifactError
    from lvla.models.checkpoint import snapshot_paths
    from lvla.tracking import stage_tracker

    folder = Path(args.snapshots) / args.method
    snapshots = snapshot_paths(folder)
    if not snapshots:
        raise ArtifactError(
            f"no snapshots in {folder}: stage 'train@{args.method}' writes them; run `dvc repro train@{args.method}`"
        )
    t = params.tracking
    logged = {
        "method": args.method,
        "entries": args.n_entries or "all",
        "split": args.split or "all",
        "seed": params.seed,
        "rate_hz": params.rate_hz,
        "eval": params.eval.model_dump(mode="json"),
        "sim": params.sim.model_dump(mode="json"),
        "monitor": {"episode_steps": params.monitor.episode_steps},
    }
    with stage_tracker(
        f"diagnose_curve@{args.method}", logged, uri=t.uri, experiment=t.experiment, enabled=t.enabled
    ) as tracker:
        diagnose_curve(args.method, snapshots, paths, params, tracker, args.n_entries, out, split=args.split)
    return 0


def _add_diagnose(sub: argparse._SubParsersAction) -> None:
    """The `diagnose` sub-commands and their options (paths default to dvc.yaml's)."""
    what = sub.add_parser("diagnose", help="diagnostics of a trained policy (measurement only)").add_subparsers(
        dest="what", required=True
    )
    policy = what.add_parser("policy", help="harness sanity, open loop, closed loop by family, grounding probe")
    curve = what.add_parser("curve", help="closed-loop metrics of every training snapshot, logged to MLflow")
    for p in (policy, curve):
        p.add_argument("method", help="a method of train.methods")
        p.add_argument("--params", default="params.yaml")
        p.add_argument("--out", help="folder for the JSON results (default: print only)")
        p.add_argument(
            "--entries",
            dest="n_entries",
            type=int,
            default=None,
            metavar="N",
            help="evaluation entries, round-robin over task families (default: all, as eval@<method>)",
        )
        p.add_argument("--split", help="only this evaluation split's entries, e.g. seen (choose settings on Seen)")
        for name, default in {**ARTIFACT_DEFAULTS, **DIAGNOSE_DEFAULTS}.items():  # --entries-file: the entries table
            flag = "entries-file" if name == "entries" else name
            p.add_argument(f"--{flag}", dest=name, default=default, help=f"(default: {default})")
        p.set_defaults(func=_diagnose)
    policy.add_argument("--checkpoint", help="diagnose this checkpoint instead of <models>/<method>.pt")
    policy.add_argument("--parts", default="harness,openloop,closed,probe", help="comma-separated subset")
    policy.add_argument(
        "--variants",
        default="",
        help="closed-loop counterfactuals: apq=N, sigma_w=X, noise=X, "
        "comma-separated (e.g. apq=10,apq=20,sigma_w=0,noise=0.5)",
    )
    policy.add_argument(
        "--openloop-frames", type=int, default=2400, help="open-loop frames, a third per phase (0: all)"
    )
    policy.add_argument("--per-task", type=int, default=5, help="probe: tau = 0 frames per (warehouse, task)")
    data = what.add_parser("supervision", help="post-training data alone: preference-pair scale, formula R² in D⁺")
    data.add_argument("--params", default="params.yaml")
    data.add_argument("--out", help="folder for supervision.json (default: print only)")
    for name, default in {
        "trajectories": ARTIFACT_DEFAULTS["trajectories"],
        "demos": DIAGNOSE_DEFAULTS["demos"],
        "pairs": SUPERVISION_PAIRS,
        "checkpoint": f"{DIAGNOSE_DEFAULTS['models']}/base.pt",
    }.items():
        data.add_argument(f"--{name}", default=default, help=f"(default: {default})")
    data.set_defaults(func=_supervision)
    crate = what.add_parser("crate", help="how exactly CRATE's QPs were solved; how far two crate outputs lie apart")
    crate.add_argument("--params", default="params.yaml")
    crate.add_argument("--envs", default=ARTIFACT_DEFAULTS["envs"], help=f"(default: {ARTIFACT_DEFAULTS['envs']})")
    crate.add_argument("--tasks", default=ARTIFACT_DEFAULTS["tasks"], help=f"(default: {ARTIFACT_DEFAULTS['tasks']})")
    crate.add_argument(
        "--instances",
        type=int,
        default=None,
        metavar="N",
        help="the first N (warehouse, task) instances (default: all, as the crate stage)",
    )
    crate.add_argument(
        "--compare",
        nargs=2,
        metavar=("A", "B"),
        help="instead: compare two crate outputs "
        "(trajectories.parquet files of the same params, e.g. from two machines)",
    )
    crate.set_defaults(func=_diagnose_crate)


def _diagnose_crate(args: argparse.Namespace) -> int:
    """`lvla diagnose crate`: the outcome of every QP solve, or two crate outputs compared."""
    from lvla.crate.generate import instance_for
    from lvla.crate.plan import CrateConfig
    from lvla.diagnose.crate import compare, compare_lines, solve_statuses, status_lines
    from lvla.scenes.tables import read_scenes

    if args.compare:
        print("\n".join(compare_lines(compare(*(_positions_by_id(Path(f)) for f in args.compare)))))
        return 0
    params = config.load(args.params)
    scenes = read_scenes(Path(args.envs), Path(args.tasks))
    tasks = list(scenes.tasks.values())[: args.instances]
    instances = [instance_for(scenes.warehouses[t.env_id], t) for t in tasks]
    result = solve_statuses(instances, CrateConfig.from_params(params.crate, params.rate_hz), params.seed)
    print("\n".join(status_lines(result)))
    return 0


def _positions_by_id(path: Path) -> dict[int, np.ndarray]:
    """{traj_id: (T, 3) positions} of a crate trajectories table."""
    from lvla.artifacts import read_table
    from lvla.crate.tables import TRAJECTORIES_SCHEMA, column_arrays

    table = read_table(path, TRAJECTORIES_SCHEMA, "crate")
    return dict(zip(table.column("traj_id").to_pylist(), column_arrays(table, "position"), strict=True))


def _supervision(args: argparse.Namespace) -> int:
    """`lvla diagnose supervision`: pair scale and formula information in the curated data."""
    from lvla.artifacts import read_table, write_json
    from lvla.curate.tables import DEMOS_SCHEMA, PAIRS_SCHEMA
    from lvla.diagnose.supervision import supervision, supervision_lines
    from lvla.models.checkpoint import load_policy

    params = config.load(args.params)
    policy, normalizer, _ = load_policy(Path(args.checkpoint), "train@base")  # its normaliser: every method's
    positions = _positions_by_id(Path(args.trajectories))
    pairs = read_table(Path(args.pairs), PAIRS_SCHEMA, "curate").select(["pos_traj_id", "neg_traj_id"]).to_pylist()
    d_plus = read_table(Path(args.demos), DEMOS_SCHEMA, "curate").to_pylist()
    result = supervision(
        [(r["pos_traj_id"], r["neg_traj_id"]) for r in pairs],
        d_plus,
        positions,
        params.render.stride,
        policy.cfg.chunk,
        normalizer,
        params.seed,
    )
    print("\n".join(supervision_lines(result)))
    if args.out:
        write_json(result, Path(args.out) / "supervision.json")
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
    prof = bench.add_parser("profile", help="where a training step's time and FLOPs go, part by part")
    prof.add_argument("--params", default="params.yaml")
    prof.add_argument("--batch-size", type=int, default=64, help="the base's batch (params: train.base.optim)")
    prof.add_argument("--steps", type=int, default=5, help="profiled steps after one warm-up step")
    prof.set_defaults(func=_bench_profile)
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

    _add_diagnose(sub)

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

    demo.add_parser(sub)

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
