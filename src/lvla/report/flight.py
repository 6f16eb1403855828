"""The flight table: how each method flies, beside how much it satisfies (issue 15's erratic-flight control).

A policy can satisfy more formulas by flying differently rather than by reading φ: faster, jerkier or over more
ground, which reaches more regions by chance. The control the issue asks for is the base flown with a disturbance
that matches a method's step length. This table gives the premise of that control for every method: its mean step
length ‖s_{t+1} − s_t‖ and path length, counted up to the first collision (a collision's bounce is not flight),
beside its STL Sat. Where a method's step length matches the base's, the base is already that control.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
import pandas as pd

from lvla.report.tables import SPLIT_NAMES, SPLITS, markdown, method_name, write_text

TITLE = "Flight: mean step length and path length (up to the first collision) beside STL Sat"
COLUMNS = ("step length (m)", "step length vs base (%)", "path length (m)", "STL Sat (%)")


def flown(trajectory: object, first_collision: int) -> np.ndarray:
    """The steps ‖s_{t+1} − s_t‖ (m) of one rollout's trajectory (H+1, 3) before its first colliding step
    (``first_collision``, −1 for none)."""
    points = np.stack([np.asarray(p, dtype=float) for p in trajectory])
    end = first_collision + 1 if first_collision >= 0 else len(points)
    return np.linalg.norm(np.diff(points[:end], axis=0), axis=1)


def _per_split(rollouts: pd.DataFrame) -> dict[str, tuple[float, float, float]]:
    """Split → (mean step length, mean path length, STL Sat %), each rollout weighted once."""
    out = {}
    for split, rows in rollouts.groupby("split", sort=True):
        steps = [flown(t, int(c)) for t, c in zip(rows.trajectory, rows.first_collision, strict=True)]
        step = float(np.nanmean([s.mean() if len(s) else np.nan for s in steps]))  # a step-0 crash has no flight
        out[str(split)] = (step, float(np.mean([s.sum() for s in steps])), 100 * float(rows.stl_sat.mean()))
    return out


def flight_frame(rollouts: Mapping[str, pd.DataFrame], reference: str = "base") -> pd.DataFrame:
    """One row per (split, method) of ``rollouts`` (method → rollouts), the step length also relative to
    ``reference``'s on the same split."""
    per = {m: _per_split(r) for m, r in rollouts.items()}
    rows, index = [], []
    for split in SPLITS:
        for method, p in per.items():
            if split not in p:
                continue
            step, path, sat = p[split]
            base = per.get(reference, {}).get(split)
            relative = 100 * (step / base[0] - 1) if base and base[0] > 0 else float("nan")
            rows.append([step, relative, path, sat])
            index.append((SPLIT_NAMES[split], method_name(method)))
    return pd.DataFrame(rows, pd.MultiIndex.from_tuples(index, names=["split", "method"]), list(COLUMNS))


def flight_markdown(frame: pd.DataFrame) -> str:
    """The table in Markdown, step lengths to 0.1 mm (they differ between methods by millimetres)."""
    step = frame[COLUMNS[0]].map(lambda v: f"{v:.4f}")
    relative = frame[COLUMNS[1]].map(lambda v: "–" if np.isnan(v) else f"{v:+.1f}")
    return markdown(frame.assign(**{COLUMNS[0]: step, COLUMNS[1]: relative}))


def write_flight(frame: pd.DataFrame, folder: Path) -> list[Path]:
    """``flight.md`` and ``flight.csv`` under ``folder`` (ours only: the paper has no such table)."""
    md, csv = Path(folder) / "flight.md", Path(folder) / "flight.csv"
    write_text(f"**{TITLE}**\n\n" + flight_markdown(frame), md)
    write_text(frame.reset_index().to_csv(index=False, float_format="%.6g"), csv)
    return [md, csv]
