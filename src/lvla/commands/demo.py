"""`lvla demo`: fly a trained policy on a formula of one's own (or replay an evaluation entry) and write a video.

    lvla demo --method logic_vla --env 3 --task 2 --formula "eventually[0:120](z >= 1.5)" --out demo.mp4
    lvla demo --compare base,stl_sft,logic_vla --entry 7 --start 1 --gif

This module is the link between the pipeline and :mod:`lvla.demo`: it reads params.yaml, the artifacts where
dvc.yaml puts them and dvc.lock (to refuse a stale checkpoint); the library knows none of them.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import yaml

from lvla import config
from lvla.commands import common
from lvla.demo import inputs
from lvla.errors import LvlaError

# What the demo reads, where dvc.yaml puts it (tests/e2e/test_demo.py checks them against dvc.yaml).
DEMO_DEFAULTS = {
    name: {**common.ARTIFACT_DEFAULTS, **common.DIAGNOSE_DEFAULTS}[name]
    for name in ("envs", "tasks", "mjcf", "bank", "entries", "models")
}


def add_parser(sub: argparse._SubParsersAction) -> None:
    demo = sub.add_parser("demo", help="fly a trained policy on your own formula and write a video")
    who = demo.add_mutually_exclusive_group(required=True)
    who.add_argument("--method", help="a key of train.methods, e.g. logic_vla")
    who.add_argument("--compare", help="several methods, comma-separated: one column each, same start and seed")
    demo.add_argument("--env", type=int, help="warehouse id (with --task and --formula)")
    demo.add_argument("--task", type=int, help="task id 0..5 of that warehouse")
    demo.add_argument("--formula", help="STL text (rtamt syntax) or the id of a bank formula")
    demo.add_argument("--entry", type=int, help="replay evaluation entry N instead (its warehouse, task, formula)")
    demo.add_argument("--start", help="X,Y,Z inside the start region (default: its centre); with --entry: index K")
    demo.add_argument("--seed", type=int, default=0, help="disturbance and flow-noise seed of your own flight")
    demo.add_argument("--out", help="video path, .mp4 or .gif (default demo.mp4, or demo.gif with --gif)")
    demo.add_argument("--gif", action="store_true", help="write a GIF (every other step) instead of an MP4")
    demo.add_argument("--fps", type=float, default=10.0, help="video frame rate (10: real time at 10 Hz)")
    demo.add_argument("--resolution", type=int, default=192, help="camera frames in the video (px)")
    demo.add_argument("--params", default="params.yaml")
    demo.add_argument("--lock", default="dvc.lock", help="refuse checkpoints other than the ones it records")
    for name, default in DEMO_DEFAULTS.items():
        demo.add_argument(f"--{name}", default=default, help=f"the {name} artifact (default: dvc.yaml's)")
    demo.set_defaults(func=run)


def _locked_md5(lock: Path, stage: str, path: Path) -> str | None:
    """The md5 dvc.lock records for ``path`` as an out of ``stage`` (None without a lock or that record)."""
    if not lock.is_file():
        return None
    outs = (yaml.safe_load(lock.read_text()) or {}).get("stages", {}).get(stage, {}).get("outs", [])
    wanted = path.resolve()
    return next((o.get("md5") for o in outs if (lock.parent / o.get("path", "")).resolve() == wanted), None)


def _request(args: argparse.Namespace, params: config.Params):
    """(methods, scene, entries, which) from the arguments, every input checked before anything loads."""
    from lvla.artifacts import read_table
    from lvla.demo.run import Scene, own_entry
    from lvla.evaluate.entries import read_entries
    from lvla.scenes.mjcf import read_mjcf
    from lvla.scenes.tables import read_scenes
    from lvla.stl.tables import BANK_SCHEMA

    names = inputs.methods(args.compare or args.method, list(params.train.methods))
    scenes = read_scenes(Path(args.envs), Path(args.tasks))
    if args.entry is not None:
        if args.env is not None or args.task is not None or args.formula is not None:
            raise inputs.DemoError("--entry replays an evaluation entry: drop --env, --task and --formula")
        per_env = read_entries(Path(args.entries), scenes, Path(args.bank))
        found = [(env, e) for env, group in per_env.items() for e in group if e.entry_id == args.entry]
        if not found:
            ids = sorted(e.entry_id for group in per_env.values() for e in group)
            raise inputs.DemoError(f"--entry {args.entry}: no evaluation entry has this id (ids {ids[0]}..{ids[-1]})")
        env, entry = found[0]
        start = _start_index(args.start, len(entry.starts))
        scene = Scene(read_mjcf(Path(args.mjcf), env), scenes.warehouses[env])
        return names, scene, per_env[env], (entry.entry_id, start)
    if args.env is None or args.task is None or args.formula is None:
        raise inputs.DemoError("give --env, --task and --formula (or --entry N to replay an evaluation entry)")
    tasks = [t for (e, t) in scenes.tasks if e == args.env]
    inputs.env_task(args.env, args.task, list(scenes.warehouses), tasks or [0])
    bank = read_table(Path(args.bank), BANK_SCHEMA, "formulas", columns=["formula_id", "text"]).to_pydict()
    text = inputs.formula(args.formula, dict(zip(bank["formula_id"], bank["text"], strict=True)), params.stl.signals)
    warehouse = scenes.warehouses[args.env]
    entry = own_entry(scenes.task(args.env, args.task), warehouse, text, inputs.start(args.start, warehouse), args.seed)
    return names, Scene(read_mjcf(Path(args.mjcf), args.env), warehouse), [entry], (-1, 0)


def _start_index(text: str | None, n: int) -> int:
    if text is None:
        return 0
    if not text.isdigit() or int(text) >= n:
        raise inputs.DemoError(f"--start {text}: with --entry, the index of an initial state, 0..{n - 1}")
    return int(text)


def _policies(names: list[str], params: config.Params, models: Path, lock: Path) -> dict:
    """Each method's (policy, processor), from the checkpoint dvc.lock records, its config checked too."""
    from lvla.models.checkpoint import load_policy
    from lvla.models.processor import Processor
    from lvla.train.methods import MethodConfig, method_policy_config

    signals = tuple(params.stl.signals)
    base = common.policy_config(params)
    out = {}
    for name in names:
        stage, path = f"train@{name}", models / f"{name}.pt"
        inputs.checkpoint(path, stage, _locked_md5(lock, stage, path))
        expected = method_policy_config(MethodConfig.from_params(name, params.train.methods[name]), base)
        try:
            policy, normalizer, _ = load_policy(path, stage, expected)
        except LvlaError as err:
            raise inputs.DemoError(f"{err} (stale); run `dvc repro {stage}`") from None
        out[name] = (policy, Processor(policy.cfg, normalizer, signals))
    return out


def run(args: argparse.Namespace) -> int:
    from lvla.demo.run import demo_video, describe, fly_methods
    from lvla.evaluate.rollout import EvalConfig

    params = config.load(args.params)
    out = inputs.output(args.out or ("demo.gif" if args.gif else "demo.mp4"))
    if args.gif and out.suffix.lower() != ".gif":
        raise inputs.DemoError(f"--gif writes a GIF: give --out a .gif path, not {out}")
    names, scene, entries, which = _request(args, params)
    policies = _policies(names, params, Path(args.models), Path(args.lock))
    signals = tuple(params.stl.signals)
    flights = fly_methods(policies, scene, entries, which, EvalConfig.from_params(params), signals)
    for flight in flights:
        print(describe(flight))
    count = demo_video(flights, scene, params.rate_hz, out, args.resolution, args.fps, signals)
    print(f"{out}: {count} frames")
    return 0
