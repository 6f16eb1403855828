"""What a person types into `lvla demo`, checked before anything flies: each bad input gets one message that says
what is wrong and what would work (the command exits with status 2 and writes nothing)."""

from __future__ import annotations

import difflib
import hashlib
import os
from collections.abc import Sequence
from pathlib import Path

import numpy as np

from lvla.errors import LvlaError
from lvla.scenes.model import Warehouse
from lvla.stl.parser import parse, to_text

VIDEO_SUFFIXES = (".mp4", ".gif")


class DemoError(LvlaError, ValueError):
    """A demo input that cannot work; the message names it and what is allowed."""


def methods(names: str, known: Sequence[str]) -> list[str]:
    """The comma-separated method names, each a key of ``train.methods``."""
    chosen = [n.strip() for n in names.split(",") if n.strip()]
    if not chosen:
        raise DemoError(f"--method/--compare: name at least one method; known: {', '.join(sorted(known))}")
    for name in chosen:
        if name not in known:
            close = difflib.get_close_matches(name, known, n=3, cutoff=0.5)
            hint = f"did you mean {' or '.join(close)}?" if close else f"known: {', '.join(sorted(known))}"
            raise DemoError(f"unknown method {name!r}: {hint}")
    return chosen


def env_task(env: int, task: int, warehouses: Sequence[int], tasks: Sequence[int]) -> None:
    if env not in warehouses:
        raise DemoError(f"--env {env}: out of range; this build has warehouses {min(warehouses)}..{max(warehouses)}")
    if task not in tasks:
        raise DemoError(f"--task {task}: out of range; warehouse {env} has tasks {min(tasks)}..{max(tasks)}")


def formula(text: str, bank: dict[int, str], signals: Sequence[str]) -> str:
    """The formula's text: ``text`` itself, or the bank formula whose id it is; parsed over ``signals``."""
    if text.strip().isdigit():
        formula_id = int(text)
        if formula_id not in bank:
            raise DemoError(f"--formula {formula_id}: no bank formula has this id (ids {min(bank)}..{max(bank)})")
        text = bank[formula_id]
    # An unknown signal is a syntax error at its position: the message names the policy's vocabulary.
    return to_text(parse(text, signals))


def start(text: str | None, warehouse: Warehouse) -> np.ndarray:
    """The initial state: ``X,Y,Z`` inside the start region S, or S's centre."""
    box = warehouse.start_box
    if text is None:
        return box.mean(axis=0)
    try:
        point = np.array([float(v) for v in text.split(",")])
    except ValueError:
        point = np.empty(0)
    if point.shape != (3,):
        raise DemoError(f"--start {text!r}: give three numbers X,Y,Z in metres, e.g. --start {_fmt(box.mean(axis=0))}")
    if not ((point >= box[0]) & (point <= box[1])).all():
        raise DemoError(
            f"--start {text}: outside the start region S of warehouse {warehouse.env_id}, "
            f"[{_fmt(box[0])}] .. [{_fmt(box[1])}]"
        )
    return point


def _fmt(point: np.ndarray) -> str:
    return ",".join(f"{v:.2f}" for v in point)


def output(path: str) -> Path:
    """The video's path: an .mp4 or .gif in a folder that exists and can be written to."""
    out = Path(path)
    if out.suffix.lower() not in VIDEO_SUFFIXES:
        raise DemoError(f"--out {path}: the video must end in {' or '.join(VIDEO_SUFFIXES)}")
    folder = out.parent if str(out.parent) else Path(".")
    if not folder.is_dir():
        raise DemoError(f"--out {path}: folder {folder} does not exist; create it or choose another")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise DemoError(f"--out {path}: folder {folder} is not writable; choose another")
    return out


def checkpoint(path: Path, stage: str, locked_md5: str | None) -> None:
    """The checkpoint exists and is the one ``dvc.lock`` records for ``stage`` (else it is stale)."""
    if not path.is_file():
        raise DemoError(f"{path}: no checkpoint; run `dvc repro {stage}`")
    if locked_md5 is not None and hashlib.md5(path.read_bytes()).hexdigest() != locked_md5:
        raise DemoError(f"{path}: not the checkpoint dvc.lock records for {stage} (stale); run `dvc repro {stage}`")
