"""Wiring shared by the stage scripts: paths from the command line, params as dvc.yaml lists them, one MLflow
run per stage, and one line (no traceback) for every error a user can cause.

dvc.yaml is the one home of every artifact path (its ``vars``): a stage's ``cmd`` passes each path it reads
or writes as ``--name path``, so a script holds no path literal. The params a stage records in MLflow (and
hashes into its ``lvla.params_hash`` tag) are exactly its DVC ``params:``, read from dvc.yaml here.
"""

from __future__ import annotations

import argparse
import os
import re
import sys
import time
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import yaml

SRC = Path(__file__).resolve().parents[1] / "src"


def own_src_first(src: Path = SRC) -> None:
    """Import ``lvla`` from this copy of the repository, in this process and in every worker it starts.

    The venv's editable install names the checkout it was installed from; a queued experiment
    (`dvc exp run --queue`) runs in a temporary copy whose stages would otherwise import the checkout's
    code, not the code their DVC deps hash.
    """
    sys.path.insert(0, str(src))
    os.environ["PYTHONPATH"] = os.pathsep.join(filter(None, (str(src), os.environ.get("PYTHONPATH"))))


own_src_first()

from lvla import config  # noqa: E402  (after own_src_first, which chooses which lvla this is)
from lvla.errors import LvlaError, ParamsError  # noqa: E402
from lvla.tracking import Tracker, stage_tracker  # noqa: E402


def loaded_sources(script: str) -> list[Path]:
    """The stage script and the source file of every ``lvla`` module this process has imported so far."""
    package = (SRC / "lvla").resolve()
    files = {Path(script).resolve()}
    for module in list(sys.modules.values()):
        path = Path(getattr(module, "__file__", None) or "/").resolve()
        if path.is_relative_to(package):
            files.add(path)
    return sorted(files)


PARAMS_FILE = Path("params.yaml")
DVC_FILE = Path("dvc.yaml")
_REFERENCE = re.compile(r"\$\{([^}]+)\}")

Body = Callable[[config.Params, Tracker, SimpleNamespace], str]


def stage_io(argv: Sequence[str], paths: Sequence[str], keyed: bool) -> SimpleNamespace:
    """``--name path`` for each of ``paths`` (all required), and the foreach key first when ``keyed``."""
    parser = argparse.ArgumentParser(description="a pipeline stage; run it with `dvc repro`, which passes these")
    if keyed:
        parser.add_argument("key", help="the foreach item (a method of train.methods)")
    for name in paths:
        parser.add_argument(f"--{name.replace('_', '-')}", dest=name, type=Path, required=True)
    return SimpleNamespace(**vars(parser.parse_args(list(argv))))


def _lookup(context: Mapping[str, Any], dotted: str) -> Any:
    node: Any = context
    for part in dotted.split("."):
        if not isinstance(node, Mapping) or part not in node:
            raise KeyError(dotted)
        node = node[part]
    return node


def _resolve(text: str, context: Mapping[str, Any]) -> str:
    """dvc.yaml's ``${a.b}`` interpolation of a string from ``context``."""
    return _REFERENCE.sub(lambda m: str(_lookup(context, m.group(1))), text)


def dvc_params(stage: str, params: Mapping[str, Any], dvc_file: Path = DVC_FILE) -> list[str]:
    """The dotted params keys dvc.yaml lists for ``stage`` (``train@base`` resolves its foreach item)."""
    stages = yaml.safe_load(dvc_file.read_text())["stages"]
    group, _, key = stage.partition("@")
    if group not in stages:
        raise ParamsError(f"{dvc_file}: no stage {group!r}; known: {sorted(stages)}")
    definition, context = stages[group], dict(params)
    if "foreach" in definition:
        items = _lookup(params, _REFERENCE.fullmatch(definition["foreach"]).group(1))
        if key not in items:
            raise ParamsError(f"{dvc_file}: stage {group!r} has no item {key!r}; known: {sorted(items)}")
        context |= {"key": key, "item": items[key]}
        definition = definition["do"]
    return [_resolve(str(p), context) for p in definition.get("params", [])]


def logged_params(keys: Sequence[str], params: Mapping[str, Any]) -> dict[str, Any]:
    """The nested mapping of exactly ``keys`` (dotted) with their values: what MLflow records and hashes."""
    out: dict[str, Any] = {}
    for dotted in keys:
        *parents, leaf = dotted.split(".")
        node = out
        for part in parents:
            node = node.setdefault(part, {})
        node[leaf] = _lookup(params, dotted)
    return out


def run_stage(stage: str, body: Body, paths: Sequence[str], keyed: bool = False) -> None:
    """Parse the stage's paths, load params, open its MLflow run, call ``body(params, tracker, io)``.

    ``io`` has one Path per name of ``paths`` (and ``io.key`` for a foreach stage, which is then
    ``<stage>@<key>``); ``body`` returns the one-line summary the stage prints.
    """
    io = stage_io(sys.argv[1:], paths, keyed)
    name = f"{stage}@{io.key}" if keyed else stage
    started = time.perf_counter()
    try:
        params = config.load(PARAMS_FILE)
        everything = params.model_dump(mode="json")
        logged = logged_params(dvc_params(name, everything), everything)
        t = params.tracking
        with stage_tracker(name, logged, uri=t.uri, experiment=t.experiment, enabled=t.enabled) as tracker:
            summary = body(params, tracker, io)
            tracker.log_metrics({"wall_time_s": time.perf_counter() - started})
    except LvlaError as err:  # its message says what is wrong and how to fix it: no traceback
        print(f"stage {name} failed: {err}", file=sys.stderr)
        raise SystemExit(1) from None
    print(f"{name}: {summary} ({time.perf_counter() - started:.1f} s)")


def fan_out_options(params: config.Params) -> dict[str, Any]:
    """The orchestration section as keyword arguments of :func:`lvla.parallel.fan_out`."""
    o = params.orchestration
    return {"runner": o.runner, "workers": o.workers, "dask_address": o.dask_address}
