"""The two commands: ``lvla diagnose policy <method>`` and ``lvla diagnose curve <method>``.

Every path comes from the caller (the CLI's defaults are dvc.yaml's); every setting from the params (the
eval's, :class:`~lvla.diagnose.settings.DiagnoseConfig`). Each diagnostic prints a few lines and, with an
output folder, writes its JSON there (``harness``, ``openloop``, ``closedloop`` and ``closedloop_rows``,
``variants``, ``probe``, ``summary``; ``curve``).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from lvla.diagnose import printout
from lvla.diagnose.closedloop import closed_loop, eval_match
from lvla.diagnose.curve import curve, write_curve_csv
from lvla.diagnose.harness import harness
from lvla.diagnose.inputs import Inputs, entry_subset, formulas_by_trajectory, load_for_diagnosis, read_inputs
from lvla.diagnose.openloop import openloop, pick_frames
from lvla.diagnose.outcomes import demo_reference, outcomes
from lvla.diagnose.probe import probe, tau0_keys
from lvla.diagnose.settings import DiagnoseConfig, Variant
from lvla.diagnose.summary import write
from lvla.tracking import Tracker

PARTS = ("harness", "openloop", "closed", "probe")


@dataclass(frozen=True)
class DiagnosePaths:
    """The artifacts a diagnosis reads; ``rollouts`` (eval@<method>'s) is compared with when it exists."""

    envs: Path
    tasks: Path
    trajectories: Path
    entries: Path
    bank: Path
    mjcf: Path
    frames: Path
    demos: Path  # D⁺: the formula a spec-conditioned policy is shown on demonstration frames
    rollouts: Path | None = None


@dataclass(frozen=True)
class Options:
    """What to run: the parts, counterfactual variants, entries (None: all) and their split (None: all), open-loop
    frames and probe frames."""

    parts: tuple[str, ...] = PARTS
    variants: tuple[Variant, ...] = ()
    entries: int | None = None
    frames: int | None = 2400
    probe_per_task: int = 5
    split: str | None = None


def _frames(paths: DiagnosePaths, params: Any, inputs: Inputs, policy) -> tuple:
    """(demonstrations with frames, candidate frame keys, formula per trajectory or None)."""
    from lvla.train.data import read_demonstrations

    demos = read_demonstrations(
        paths.trajectories,
        paths.envs,
        paths.tasks,
        paths.bank,
        paths.frames,
        params.render.resolution,
        policy.cfg.chunk,
        params.monitor.episode_steps,
    )
    formula_of = None if policy.cfg.spec_input == "none" else formulas_by_trajectory(paths.demos, paths.bank)
    keys = np.array(
        [k for k in sorted(demos.frame_index) if k[0] in inputs.demos and (formula_of is None or k[0] in formula_of)],
        dtype=np.int64,
    ).reshape(-1, 2)
    return demos, keys, formula_of


def _formulas(formula_of: dict[int, str] | None, keys: np.ndarray) -> list[str] | None:
    return None if formula_of is None else [formula_of[int(t)] for t in keys[:, 0]]


def diagnose_policy(
    method: str,
    checkpoint: Path,
    paths: DiagnosePaths,
    params: Any,
    options: Options | None = None,
    out: Path | None = None,
    echo: Callable[[str], None] = print,
) -> dict:
    """Run the chosen diagnostics of one checkpoint; print, write JSON to ``out``, return everything."""
    options = options or Options()
    cfg = DiagnoseConfig.from_params(params)
    inputs = read_inputs(paths.envs, paths.tasks, paths.trajectories, paths.entries, paths.bank, paths.mjcf)
    result: dict = {"method": method, "checkpoint": str(checkpoint), "parts": list(options.parts), "timings_s": {}}

    def part(name: str, fn: Callable[[], Any], lines: Callable[[Any], list[str]]) -> Any:
        started = time.perf_counter()
        value = fn()
        result["timings_s"][name] = round(time.perf_counter() - started, 1)
        path = write(value, out, name)
        echo(f"== {name} ({result['timings_s'][name]} s)" + (f" -> {path}" if path else ""))
        for line in lines(value):
            echo(line)
        result[name] = value
        return value

    if "harness" in options.parts:
        part("harness", lambda: harness(inputs, cfg), printout.harness_lines)
    if not {"openloop", "closed", "probe"} & set(options.parts) and not options.variants:
        write(result, out, "summary")
        return result
    policy, processor, _ = load_for_diagnosis(checkpoint, f"train@{method}", cfg.signals, params.render.resolution)
    seed = cfg.seed
    if {"openloop", "probe"} & set(options.parts):
        demos, keys, formula_of = _frames(paths, params, inputs, policy)
        lengths = {t: len(d.position) for t, d in inputs.demos.items()}
        if "openloop" in options.parts:
            picked = pick_frames(keys, lengths, options.frames, seed)
            formulas = _formulas(formula_of, picked)
            part(
                "openloop",
                lambda: openloop(policy, processor, demos, inputs.demos, picked, formulas, seed),
                printout.openloop_lines,
            )
        if "probe" in options.parts:
            allowed = {t: d for t, d in inputs.demos.items() if formula_of is None or t in formula_of}
            tau0 = tau0_keys(demos, allowed, options.probe_per_task, seed)
            part(
                "probe",
                lambda: probe(
                    policy, processor, demos, inputs.demos, inputs.scenes, tau0, _formulas(formula_of, tau0), seed
                ),
                printout.probe_lines,
            )
    per_env = entry_subset(inputs, options.entries, options.split)
    reference = demo_reference(inputs.demos, cfg.eval.episode_steps, cfg.eval.sim.rate_hz)
    if "closed" in options.parts:
        part(
            "closedloop",
            lambda: _closed(policy, processor, inputs, per_env, cfg, reference, paths, out),
            lambda c: [*printout.closed_lines(c["summary"]), printout.match_line(c["eval_match"])],
        )
    if options.variants:

        def variants() -> dict:
            return {
                v.name: {
                    "variant": asdict(v),
                    "summary": outcomes(
                        closed_loop(policy, processor, inputs, per_env, cfg, v), reference, cfg.eval.sim.rate_hz
                    )[1],
                }
                for v in options.variants
            }

        def lines(vs: dict) -> list[str]:
            return [line for name, v in vs.items() for line in printout.closed_lines(v["summary"], name)]

        part("variants", variants, lines)
    write(result, out, "summary")
    return result


def _closed(
    policy,
    processor,
    inputs: Inputs,
    per_env: dict,
    cfg: DiagnoseConfig,
    reference: dict,
    paths: DiagnosePaths,
    out: Path | None,
) -> dict:
    """The eval's closed loop, its rows (written to ``closedloop_rows``), summary and the match with eval@<method>."""
    records = closed_loop(policy, processor, inputs, per_env, cfg)
    rows, summary = outcomes(records, reference, cfg.eval.sim.rate_hz)
    write(rows, out, "closedloop_rows")
    match: dict = {"rollouts": 0}
    if paths.rollouts is not None and Path(paths.rollouts).is_file():
        from lvla.artifacts import read_table
        from lvla.evaluate.tables import ROLLOUTS_SCHEMA

        match = eval_match(records, read_table(paths.rollouts, ROLLOUTS_SCHEMA, "eval"))
    # with a subset of the entries the batches differ from the eval's: equal up to float summation order only
    match["batches_as_eval"] = per_env is inputs.entries
    return {"entries": sum(len(es) for es in per_env.values()), "summary": summary, "eval_match": match}


def diagnose_curve(
    method: str,
    snapshots: list[Path],
    paths: DiagnosePaths,
    params: Any,
    tracker: Tracker,
    entries: int | None = None,
    out: Path | None = None,
    echo: Callable[[str], None] = print,
    split: str | None = None,
) -> dict:
    """The closed-loop summary of every snapshot on the same ``entries`` of ``split`` (None: all), logged at its
    step."""
    cfg = DiagnoseConfig.from_params(params)
    inputs = read_inputs(paths.envs, paths.tasks, paths.trajectories, paths.entries, paths.bank, paths.mjcf)
    per_env = entry_subset(inputs, entries, split)
    reference = demo_reference(inputs.demos, cfg.eval.episode_steps, cfg.eval.sim.rate_hz)
    echo(f"== curve of {method}: {len(snapshots)} snapshots, {sum(len(es) for es in per_env.values())} entries")

    def evaluate(policy, processor) -> dict:
        records = closed_loop(policy, processor, inputs, per_env, cfg)
        return outcomes(records, reference, cfg.eval.sim.rate_hz)[1]

    def load(path: Path) -> tuple:
        return load_for_diagnosis(path, f"train@{method}", cfg.signals, params.render.resolution)

    rows = curve(snapshots, load, evaluate, tracker, lambda step, s: echo(printout.curve_line(step, s)))
    result = {"method": method, "snapshots": [str(p) for p in snapshots], "curve": rows}
    path = write(result, out, "curve")
    if path:
        table = write_curve_csv(rows, Path(out) / "curve.csv")  # for `dvc plots show <out>/curve.csv -x step`
        echo(f"wrote {path} and {table}")
    return result
