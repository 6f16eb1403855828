"""`lvla bench …`: the benchmarks behind the README's Benchmarks table (`make bench` runs them all)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from lvla import config
from lvla.commands import common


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


def _bench_crate(args: argparse.Namespace) -> int:
    from lvla.bench.crate import TARGET_SCALE_S, bench_reuse, bench_scale, report_reuse, report_scale
    from lvla.crate.plan import CrateConfig

    params = config.load(args.params, args.profile)
    spec = CrateConfig.from_params(params.crate, params.rate_hz)
    instances = common.scene_instances(params)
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
    res, instances = params.render.resolution, common.scene_instances(params)[: args.instances]
    warehouses = common.scene_warehouses(params)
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

    params = config.load(args.params)
    warehouse = common.scene_warehouses(params)[0]
    base = common.policy_config(params)
    for spec in args.variants:
        cfg = replace(base, spec_input=spec)
        print(report(cfg, bench_policy(cfg, warehouse, args.batch_size)))
    return 0


def _bench_profile(args: argparse.Namespace) -> int:
    from lvla.bench.profile import profile_step, report

    params = config.load(args.params)
    cfg = common.policy_config(params)
    print(report(cfg, profile_step(cfg, common.scene_warehouses(params)[0], args.batch_size, args.steps)))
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


def _bench_eval(args: argparse.Namespace) -> int:
    from lvla.bench.evaluation import bench_eval, report
    from lvla.evaluate.counterfactual import reads_formula
    from lvla.evaluate.entries import read_entries
    from lvla.evaluate.rollout import EvalConfig
    from lvla.models.checkpoint import load_policy
    from lvla.models.processor import Processor
    from lvla.scenes.mjcf import read_mjcf
    from lvla.scenes.tables import read_scenes

    params = config.load(args.params)
    paths = {**common.ARTIFACT_DEFAULTS, **common.DIAGNOSE_DEFAULTS}
    scenes = read_scenes(Path(paths["envs"]), Path(paths["tasks"]))
    entries = read_entries(Path(paths["entries"]), scenes, Path(paths["bank"]))
    stage = f"train@{args.method}"
    policy, normalizer, _ = load_policy(Path(paths["models"]) / f"{args.method}.pt", stage)
    processor = Processor(policy.cfg, normalizer, tuple(params.stl.signals))
    env = args.env if args.env is not None else min(entries)
    result = bench_eval(
        policy,
        processor,
        read_mjcf(Path(paths["mjcf"]), env),
        scenes.warehouses[env],
        entries[env],
        EvalConfig.from_params(params),
    )
    total = sum(len(e.starts) for group in entries.values() for e in group)
    print(report(args.method, result, total, reads_formula(policy.cfg.spec_input)))
    return 0


def add_parser(sub: argparse._SubParsersAction) -> None:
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
    ev = bench.add_parser("eval", help="one warehouse's closed-loop evaluation: render, batch, inference, simulator")
    ev.add_argument("method", nargs="?", default="logic_vla", help="a trained method (default logic_vla)")
    ev.add_argument("--env", type=int, help="the warehouse (default: the first with entries)")
    ev.add_argument("--params", default="params.yaml")
    ev.set_defaults(func=_bench_eval)
    noop = bench.add_parser("noop", help="`dvc repro` on an up-to-date pipeline (run after `make repro`)")
    noop.add_argument("--repeats", type=int, default=3)
    noop.set_defaults(func=_bench_noop)
