"""Training-seed replicas: each method and its replicas ``<method>_seed<k>`` side by side, with mean and range.

A replica has its method's settings under another key of ``train.methods``, so its training seed (derived from
the key) differs and nothing else does (``profiles/seeds.yaml``); it is evaluated on the same entries, initial
states and seeds. This is reporting, not choosing: every split is shown.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from lvla.errors import LvlaError
from lvla.report.tables import REPLICA, SPLIT_NAMES, SPLITS, method_name

RATES = (("stl_sat", "STL Sat"), ("nl_task", "NL task"), ("collision", "collisions"))


def by_seed(method: str, methods: Sequence[str]) -> dict[int, str]:
    """Seed → key of ``method`` and its replicas in ``methods``, in seed order (the method itself is seed 1)."""
    found = {int(m["seed"]): k for k in methods if (m := REPLICA.match(k)) and m["method"] == method}
    return dict(sorted(({1: method} | found).items()))


def _spread(values: Sequence[float], sign: str = "") -> str:
    f = f"{sign}.1f"
    return f"{sum(values) / len(values):{f}} [{min(values):{f}}, {max(values):{f}}]"


def rates_markdown(metrics: Mapping[str, Mapping[str, Any]], method: str) -> str:
    """One row per replica of ``method`` (its eval summary, ``reports/metrics/<m>.json``): STL Sat, NL task and
    collisions per split, then their mean [min, max] over the replicas."""
    names = [m for m in by_seed(method, list(metrics)).values() if m in metrics]
    cols = [(split, key) for split in SPLITS for key, _ in RATES]
    head = ["replica", *(f"{SPLIT_NAMES[s]} {n} (%)" for s in SPLITS for _, n in RATES)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for m in names:
        lines.append("| " + " | ".join([method_name(m), *(f"{metrics[m][s][k]:.1f}" for s, k in cols)]) + " |")
    spread = [_spread([metrics[m][s][k] for m in names]) for s, k in cols]
    lines.append("| " + " | ".join([f"mean [min, max] of {len(names)}", *spread]) + " |")
    return "\n".join(lines) + "\n"


def paired_markdown(paired: Mapping[str, Mapping[str, Any]], a: str, b: str, methods: Sequence[str]) -> str:
    """``a`` − ``b`` in STL Sat (points, same rollouts) for each seed k that has both replicas and their
    comparison in ``paired`` (reports/paired_comparisons.json), with the interval and McNemar p; then the mean
    [min, max] of the differences."""
    mine, theirs = by_seed(a, methods), by_seed(b, methods)
    pairs = {k: (x, theirs[k]) for k, x in mine.items() if k in theirs and f"{x}_vs_{theirs[k]}" in paired}
    if not pairs:
        raise LvlaError(
            f"seeds: no comparison {a}_vs_{b} (or of its replicas) in the paired comparisons; add it "
            "to report.comparisons and rerun the report"
        )
    splits = [s for s in (*SPLITS, "all") if all(s in paired[f"{x}_vs_{y}"] for x, y in pairs.values())]
    head = ["training seed", *(f"{SPLIT_NAMES.get(s, 'all rollouts')}: difference [CI], p" for s in splits)]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for k, (x, y) in pairs.items():
        per = paired[f"{x}_vs_{y}"]
        cells = [
            f"{per[s]['difference']:+.1f} [{per[s]['ci'][0]:+.1f}, {per[s]['ci'][1]:+.1f}], p {per[s]['mcnemar_p']:.3g}"
            for s in splits
        ]
        lines.append("| " + " | ".join([f"{k} (`{x}` − `{y}`)", *cells]) + " |")
    spread = [_spread([paired[f"{x}_vs_{y}"][s]["difference"] for x, y in pairs.values()], "+") for s in splits]
    lines.append("| " + " | ".join([f"mean [min, max] of {len(pairs)}", *spread]) + " |")
    return "\n".join(lines) + "\n"
