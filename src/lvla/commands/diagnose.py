"""`lvla diagnose policy|curve|supervision|coverage|crate`: measurements of a policy, the curated data and CRATE."""

from __future__ import annotations

import argparse
from pathlib import Path

from lvla import config
from lvla.commands import common
from lvla.errors import ParamsError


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


def _diagnose_crate(args: argparse.Namespace) -> int:
    """`lvla diagnose crate`: the outcome of every QP solve, or two crate outputs compared."""
    from lvla.crate.generate import instance_for
    from lvla.crate.plan import CrateConfig
    from lvla.diagnose.crate import compare, compare_lines, solve_statuses, status_lines
    from lvla.scenes.tables import read_scenes

    if args.compare:
        print("\n".join(compare_lines(compare(*(common.positions_by_id(Path(f)) for f in args.compare)))))
        return 0
    params = config.load(args.params)
    scenes = read_scenes(Path(args.envs), Path(args.tasks))
    tasks = list(scenes.tasks.values())[: args.instances]
    instances = [instance_for(scenes.warehouses[t.env_id], t) for t in tasks]
    result = solve_statuses(instances, CrateConfig.from_params(params.crate, params.rate_hz), params.seed)
    print("\n".join(status_lines(result)))
    return 0


def _supervision(args: argparse.Namespace) -> int:
    """`lvla diagnose supervision`: pair scale and formula information in the curated data."""
    from lvla.artifacts import read_table, write_json
    from lvla.curate.tables import DEMOS_SCHEMA, PAIRS_SCHEMA
    from lvla.diagnose.supervision import supervision, supervision_lines
    from lvla.models.checkpoint import load_policy

    params = config.load(args.params)
    policy, normalizer, _ = load_policy(Path(args.checkpoint), "train@base")  # its normaliser: every method's
    positions = common.positions_by_id(Path(args.trajectories))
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


def _coverage(args: argparse.Namespace) -> int:
    """`lvla diagnose coverage`: what rule F's per-group cap keeps of the (group, φ) combinations F and G admit."""
    from lvla.artifacts import read_table, write_json
    from lvla.crate.tables import TRAJECTORIES_SCHEMA, starts_frame
    from lvla.curate.construct import CurateConfig
    from lvla.diagnose.coverage import admitted, cap_table, coverage_lines
    from lvla.monitor.tables import ROBUSTNESS_SCHEMA
    from lvla.scenes.tables import read_warehouses
    from lvla.stl.tables import BANK_SCHEMA

    caps = _caps(args.caps)
    params = config.load(args.params)
    spec = CurateConfig.from_params(params.curate)
    columns = ["traj_id", "env_id", "task_id", "n_samples", "position"]
    rollouts = starts_frame(read_table(Path(args.trajectories), TRAJECTORIES_SCHEMA, "crate", columns=columns))
    regions = {e: w.start_box for e, w in read_warehouses(Path(args.envs)).items()}
    robustness = read_table(Path(args.robustness), ROBUSTNESS_SCHEMA, "monitor").to_pandas()
    bank = read_table(Path(args.bank), BANK_SCHEMA, "formulas").to_pandas()
    train_ids = bank.loc[bank["split"] == "train", "formula_id"].to_numpy()
    labelled, paired = admitted(rollouts, regions, robustness, train_ids, spec)
    lengths = rollouts.set_index("traj_id")["n_samples"]
    rows = cap_table(labelled, paired, lengths, caps, spec.window_stride, params.seed)
    print("\n".join(coverage_lines(rows, params.curate.max_formulas_per_group)))
    if args.out:
        write_json({"caps": rows}, Path(args.out) / "coverage.json")
    return 0


def _caps(text: str) -> list[int]:
    try:
        caps = [int(c) for c in text.split(",") if c.strip()]
    except ValueError:
        caps = []
    if not caps or min(caps) < 0:
        raise ParamsError(f"--caps: {text!r} is not a comma-separated list of counts >= 0 (0: no cap), e.g. 6,24,0")
    return caps


def add_parser(sub: argparse._SubParsersAction) -> None:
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
        for name, default in {
            **common.ARTIFACT_DEFAULTS,
            **common.DIAGNOSE_DEFAULTS,
        }.items():  # --entries-file: the entries table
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
        "trajectories": common.ARTIFACT_DEFAULTS["trajectories"],
        "demos": common.DIAGNOSE_DEFAULTS["demos"],
        "pairs": common.SUPERVISION_PAIRS,
        "checkpoint": f"{common.DIAGNOSE_DEFAULTS['models']}/base.pt",
    }.items():
        data.add_argument(f"--{name}", default=default, help=f"(default: {default})")
    data.set_defaults(func=_supervision)
    cover = what.add_parser("coverage", help="curated data alone: the (group, φ) combinations each per-group cap keeps")
    cover.add_argument("--params", default="params.yaml")
    cover.add_argument(
        "--caps", default="6,12,24,48,0", help="per-group caps to compare, 0: none (default: %(default)s)"
    )
    cover.add_argument("--out", help="folder for coverage.json (default: print only)")
    for name, default in {
        "trajectories": common.ARTIFACT_DEFAULTS["trajectories"],
        "envs": common.ARTIFACT_DEFAULTS["envs"],
        "robustness": common.COVERAGE_ROBUSTNESS,
        "bank": common.DIAGNOSE_DEFAULTS["bank"],
    }.items():
        cover.add_argument(f"--{name}", default=default, help=f"(default: {default})")
    cover.set_defaults(func=_coverage)
    crate = what.add_parser("crate", help="how exactly CRATE's QPs were solved; how far two crate outputs lie apart")
    crate.add_argument("--params", default="params.yaml")
    crate.add_argument(
        "--envs", default=common.ARTIFACT_DEFAULTS["envs"], help=f"(default: {common.ARTIFACT_DEFAULTS['envs']})"
    )
    crate.add_argument(
        "--tasks", default=common.ARTIFACT_DEFAULTS["tasks"], help=f"(default: {common.ARTIFACT_DEFAULTS['tasks']})"
    )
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
