"""Report figures: ablation bars (Figure 3 analogue), ρ histograms, closed-loop rollouts over the scene."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd

from lvla.report.plotting import plt, save_png
from lvla.report.tables import ABLATION_SPLITS, ABLATIONS, METHOD_NAMES, SPLIT_NAMES, SPLITS
from lvla.report.tasks_figure import top_view
from lvla.scenes.tables import Scenes


def ablation_bars(metrics: Mapping, paper: Mapping, path: Path) -> Path:
    """One panel per ablation and split: STL Sat and NL Task per variant, ours solid, the paper's hatched."""
    fig, axes = plt.subplots(len(ABLATION_SPLITS), len(ABLATIONS), figsize=(12, 6.5), dpi=120, squeeze=False)
    for col, (key, title, rows) in enumerate(ABLATIONS):
        for row, split in enumerate(ABLATION_SPLITS):
            ax, x = axes[row, col], np.arange(len(rows))
            for j, (metric, colour) in enumerate((("stl_sat", "tab:blue"), ("nl_task", "tab:orange"))):
                k = paper[key]["columns"].index(metric)
                ours = [metrics[m][split][metric] for m in rows.values()]
                theirs = [paper[key][split][r][k] for r in rows]
                label = "STL Sat" if metric == "stl_sat" else "NL Task"
                ax.bar(x + (2 * j - 1.5) * 0.2, ours, 0.2, color=colour, label=f"{label} (ours)")
                ax.bar(
                    x + (2 * j - 0.5) * 0.2, theirs, 0.2, color="none", ec=colour, hatch="//", label=f"{label} (paper)"
                )
            ax.set_xticks(x, list(rows), fontsize=8)
            ax.set_ylim(0, 100)
            ax.set_title(f"{title}\n{SPLIT_NAMES[split]}", fontsize=8)
            ax.grid(axis="y", alpha=0.3)
    axes[0, 0].set_ylabel("%")
    axes[1, 0].set_ylabel("%")
    axes[0, -1].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    return save_png(fig, path)


def rho_histograms(rollouts: Mapping[str, pd.DataFrame], path: Path, bins: int = 30) -> Path:
    """ρ of every closed-loop rollout, one row per method, one column per split; the line is ρ = 0."""
    methods = list(rollouts)
    values = np.concatenate([f.rho.to_numpy() for f in rollouts.values()])
    lo, hi = np.percentile(values, [0.5, 99.5]) if len(values) else (-1.0, 1.0)
    edges = np.linspace(min(lo, -0.1), max(hi, 0.1), bins + 1)
    fig, axes = plt.subplots(
        len(methods), len(SPLITS), figsize=(10, 1.4 * len(methods) + 0.8), dpi=110, sharex=True, squeeze=False
    )
    for i, method in enumerate(methods):
        for j, split in enumerate(SPLITS):
            ax, rho = axes[i, j], rollouts[method].query("split == @split").rho.to_numpy()
            ax.hist(np.clip(rho[rho >= 0], edges[0], edges[-1]), edges, color="tab:green")
            ax.hist(np.clip(rho[rho < 0], edges[0], edges[-1]), edges, color="tab:red")
            ax.axvline(0.0, color="k", lw=0.8)
            ax.tick_params(labelsize=7)
            if i == 0:
                ax.set_title(SPLIT_NAMES[split], fontsize=9)
            if j == 0:
                ax.set_ylabel(METHOD_NAMES.get(method, method), fontsize=7, rotation=0, ha="right")
    for ax in axes[-1]:
        ax.set_xlabel("ρ (m)", fontsize=8)
    fig.suptitle("Robustness of closed-loop rollouts (green: satisfied, ρ ≥ 0)", fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.98))
    return save_png(fig, path)


def rollouts_figure(examples: Sequence[dict], path: Path) -> Path:
    """Per example entry, a top view of its warehouse with two methods' rollouts from the same starts.

    ``examples``: dicts with ``warehouse``, ``task``, ``formula``, ``split`` and ``paths``
    ({method: [(trajectory (T, 3), rho)]}).
    """
    palette = ("tab:red", "tab:blue", "tab:green", "tab:purple")
    fig, axes = plt.subplots(1, len(examples), figsize=(4.6 * len(examples), 4.6), dpi=120, squeeze=False)
    for ax, ex in zip(axes[0], examples, strict=True):
        top_view(ax, ex["warehouse"], ex["task"], [])
        for (method, runs), colour in zip(ex["paths"].items(), palette, strict=False):
            for k, (trajectory, rho) in enumerate(runs):
                label = f"{METHOD_NAMES.get(method, method)}" if k == 0 else None
                ax.plot(
                    trajectory[:, 0],
                    trajectory[:, 1],
                    color=colour,
                    lw=1.0,
                    ls="-" if rho >= 0 else "--",
                    alpha=0.85,
                    label=label,
                )
                ax.plot(*trajectory[0, :2], "k.", ms=4)
        sat = {m: sum(r >= 0 for _, r in runs) for m, runs in ex["paths"].items()}
        counts = ", ".join(f"{METHOD_NAMES.get(m, m)} {n}/{len(ex['paths'][m])}" for m, n in sat.items())
        ax.set_title(
            f"{ax.get_title()}\n{SPLIT_NAMES.get(ex['split'], ex['split'])}: {ex['formula'][:60]}\nsatisfied: {counts}",
            fontsize=6.5,
        )
        ax.legend(fontsize=6, loc="lower right")
    fig.suptitle("Closed-loop rollouts, same entry and initial states (solid: ρ ≥ 0, dashed: violated)", fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    return save_png(fig, path)


def rollout_examples(
    entries: pd.DataFrame,
    rollouts: Mapping[str, pd.DataFrame],
    scenes: Scenes,
    texts: Mapping[int, str],
    methods: Sequence[str],
    n: int,
) -> list[dict]:
    """The ``n`` entries where ``methods[1]`` satisfies most more often than ``methods[0]`` (stable order), as
    :func:`rollouts_figure` examples."""
    first, second = (rollouts[m].groupby("entry_id").stl_sat.mean() for m in methods)
    gain = (second - first).sort_values(ascending=False, kind="stable")
    rows, out = entries.set_index("entry_id"), []
    for entry_id in gain.index[:n]:
        row, runs = rows.loc[entry_id], {}
        for m in methods:
            mine = rollouts[m][rollouts[m].entry_id == entry_id]
            runs[m] = [(np.asarray(t.tolist()), rho) for t, rho in zip(mine.trajectory, mine.rho, strict=True)]
        out.append(
            {
                "warehouse": scenes.warehouses[int(row.env_id)],
                "task": scenes.task(row.env_id, row.task_id),
                "formula": texts[int(row.formula_id)],
                "split": row.split,
                "paths": runs,
            }
        )
    return out
