"""The `lvla` command: params checks, profiles, benchmarks."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from pathlib import Path

from lvla import config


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
    from lvla.stl.bank import build_bank_for

    params = config.load(args.params)
    bank = build_bank_for(params.formulas, params.stl.signals, params.seed)  # the bank the formulas stage writes
    workspace = [params.formulas.thresholds[s] for s in params.stl.signals]
    result = run_stl_bench(
        list(bank.text), params.stl.signals, workspace, args.formulas, args.trajectories, args.steps, args.scale
    )
    print(report(result, min(args.formulas, len(bank)), args.trajectories, args.steps))
    return 0 if result.identical and result.ratio >= TARGET_RATIO else 1


def _scene_instances(params: config.Params) -> list:
    """The CRATE instances of the warehouses and tasks the scenes stage builds from ``params``."""
    from lvla.crate import instance_for
    from lvla.scenes import SceneSpec, generate_warehouse, make_tasks
    from lvla.seeds import rng_for

    spec = SceneSpec(**params.scenes.model_dump(exclude={"n_envs"}))
    out = []
    for env in range(params.scenes.n_envs):
        warehouse = generate_warehouse(env, spec, rng_for(params.seed, "scenes", env))
        out += [instance_for(warehouse, t) for t in make_tasks(warehouse, rng_for(params.seed, "scenes", "tasks", env))]
    return out


def _bench_crate(args: argparse.Namespace) -> int:
    from lvla.bench.crate import TARGET_REUSE, TARGET_SCALE_S, bench_reuse, bench_scale, report_reuse, report_scale
    from lvla.crate import crate_spec

    params = config.load(args.params, args.profile)
    spec = crate_spec(params.crate, params.rate_hz)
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
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except config.ParamsError as err:
        print(err, file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
