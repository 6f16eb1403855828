"""The learning curve: the closed-loop metrics of every weight snapshot a training stage kept.

``train@<method>`` writes evenly spaced snapshots (:func:`lvla.models.checkpoint.snapshot_paths`); each is
rolled out on the same entries with the same seeds, and its headline and per-family numbers are logged
to the tracker as metrics at the snapshot's training step, and, with an output folder, written as one CSV
row per snapshot (``curve.csv``: ``step``, then ``<family>/<metric>``), the file ``dvc plots show`` reads.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping
from pathlib import Path

import pandas as pd

from lvla.artifacts import atomic_path
from lvla.diagnose.summary import progress
from lvla.tracking import Tracker

HEADLINE = ("nl_task", "stl_sat", "first_target_reach", "collision", "stage_2", "stage_3")
DETAIL = ("first_target_min_dist_m", "first_collision_step", "mean_cmd_speed_mps")


def snapshot_step(path: Path, state: dict) -> int:
    """The training step of a snapshot: its ``step`` entry, else the number in its ``step_NNNNNNN.pt`` name."""
    if "step" in state:
        return int(state["step"])
    found = re.search(r"step_(\d+)", Path(path).stem)
    if not found:
        raise ValueError(f"{path}: neither a 'step' entry nor a step_NNNNNNN name")
    return int(found.group(1))


def curve_metrics(summary: dict) -> dict[str, float]:
    """``<family>/<metric>``: the rates of :data:`HEADLINE` and the medians of :data:`DETAIL`, where defined."""
    out = {}
    for family, block in summary.items():
        for key in HEADLINE:
            if isinstance(block.get(key), (int, float)):
                out[f"{family}/{key}"] = float(block[key])
        for key in DETAIL:
            if isinstance(block.get(key), dict) and "median" in block[key]:
                out[f"{family}/{key}_median"] = float(block[key]["median"])
    return out


def curve(
    snapshots: list[Path],
    load: Callable[[Path], tuple],
    evaluate: Callable[..., dict],
    tracker: Tracker,
    on_row: Callable[[int, dict], None] | None = None,
) -> dict[int, dict]:
    """{step: summary by family} for every snapshot; ``load(path)`` gives (policy, processor, raw checkpoint),
    ``evaluate(policy, processor)`` the summary; each is logged at its step (and shown by ``on_row``)."""
    out: dict[int, dict] = {}
    for path in progress(snapshots, "snapshots", len(snapshots)):
        policy, processor, state = load(path)
        step = snapshot_step(path, state)
        summary = evaluate(policy, processor)
        tracker.log_metrics(curve_metrics(summary), step=step)
        out[step] = summary
        if on_row is not None:
            on_row(step, summary)
    return dict(sorted(out.items()))


def write_curve_csv(rows: Mapping[int, dict], path: Path) -> Path:
    """One row per snapshot step: ``step`` and every :func:`curve_metrics` column (empty where a step lacks one)."""
    frame = pd.DataFrame([{"step": step} | curve_metrics(summary) for step, summary in sorted(rows.items())])
    with atomic_path(path) as tmp:
        frame.to_csv(tmp, index=False, float_format="%.6g")
    return path
