"""A sweep table: one row per experiment of one method, on the split settings are chosen on (Seen) only.

Each row names the experiment's overrides and shows what choosing uses: the held-out preference check of
Stage 2 (Δ_i > 0 on pairs of P the stage never trained on) and the Seen split's rates with their 95 % intervals.
The Unseen splits are left out on purpose: they are for reporting, never for choosing.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from lvla.mappings import flatten

CHOICE_SPLIT = "seen"
RATES = (("stl_sat", "STL Sat"), ("nl_task", "NL task"), ("collision", "collisions"))


@dataclass(frozen=True)
class SweepRow:
    """One experiment: its name, its params overrides (dotted key → value), its eval metrics
    (``reports/metrics/<method>.json``) and its training metrics (``reports/metrics/train/<method>.json``)."""

    name: str
    overrides: Mapping[str, Any]
    eval_metrics: Mapping[str, Mapping[str, Any]]
    train_metrics: Mapping[str, Any]


def _rate(split: Mapping[str, Any], key: str) -> str:
    if f"{key}_ci" not in split:  # `dvc exp show` keeps scalar metrics only; the committed file has the interval
        return f"{split[key]:.1f}"
    low, high = split[f"{key}_ci"]
    return f"{split[key]:.1f} [{low:.1f}, {high:.1f}]"


def _gap(split: Mapping[str, Any]) -> str:
    g = split.get("conditioning_gap")
    if not g:
        return "–"
    return f"{g['difference']:+.1f} [{g['ci'][0]:+.1f}, {g['ci'][1]:+.1f}]"


def _held_out(train: Mapping[str, Any]) -> str:
    after = train.get("held_out_delta_positive_after")
    return "–" if after is None else f"{100 * after:.1f}"


def _overrides(overrides: Mapping[str, Any]) -> str:
    return ", ".join(f"`{k}={v}`" for k, v in sorted(overrides.items())) or "(the default)"


def sweep_markdown(rows: Sequence[SweepRow]) -> str:
    """The table: experiment, overrides, held-out Δ > 0 (%), and the Seen split's STL Sat, NL task, collisions
    and conditioning gap (own φ − swapped φ, points), each with its 95 % interval."""
    head = [
        "experiment",
        "overrides",
        "held-out Δ > 0 (%)",
        *(f"Seen {n} (%)" for _, n in RATES),
        "Seen conditioning gap",
    ]
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for r in rows:
        split = r.eval_metrics[CHOICE_SPLIT]
        cells = [
            r.name,
            _overrides(r.overrides),
            _held_out(r.train_metrics),
            *(_rate(split, k) for k, _ in RATES),
            _gap(split),
        ]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


NOT_RESULTS = ("tracking.", "orchestration.")  # params that change no result (in no stage's DVC params)


Reader = Callable[[str, str], "Mapping[str, Any] | None"]  # (rev, path) -> the file as committed at rev


def _data(state: Mapping[str, Any], path: str, read: Reader | None) -> Mapping[str, Any]:
    """The metrics file at ``path`` of one state; empty where `dvc exp show` has none (a queued experiment, whose
    stash commit still holds the baseline's files, or one that did not write it)."""
    shown = ((state.get("data") or {}).get("metrics", {}).get(path) or {}).get("data") or {}
    committed = read(str(state["rev"]), path) if read and shown else None
    return shown if committed is None else committed


def _running(state: Mapping[str, Any]) -> bool:
    """An experiment still running: `dvc exp show` reports its temporary workspace, not a commit."""
    return (state.get("data") or {}).get("rev") == "workspace"


def _params(state: Mapping[str, Any]) -> dict[str, Any]:
    return flatten(((state.get("data") or {}).get("params", {}).get("params.yaml") or {}).get("data") or {})


def rows_from_experiments(
    shown: Sequence[Mapping[str, Any]], method: str, read: Reader | None = None
) -> list[SweepRow]:
    """The rows of ``method`` from the JSON that ``dvc exp show --json`` prints (a list of commits, each with its
    experiments as ranges of states): the baseline commit first, then each finished experiment based on it.
    An experiment's overrides are the params that differ from its baseline's, results-neutral ones left out.
    ``read(rev, path)``, where given, returns a metrics file as committed at that rev (with its intervals, which
    `dvc exp show` drops), or None to use what `dvc exp show` printed."""
    rows = []
    for commit in shown:
        if commit.get("rev") == "workspace" or not commit.get("data"):
            continue
        base = _params(commit)
        states = [commit] + [s for r in commit.get("experiments") or [] for s in r.get("revs", [])[:1]]
        for state in states:
            if _running(state):
                continue  # its metrics so far are the baseline's, copied into its workspace
            metrics = _data(state, f"reports/metrics/{method}.json", read)
            if CHOICE_SPLIT not in metrics:
                continue  # queued, failed, or an experiment that did not evaluate this method
            changed = {k: v for k, v in _params(state).items() if base.get(k) != v and not k.startswith(NOT_RESULTS)}
            name = state.get("name") or f"{str(state['rev'])[:7]} (baseline)"
            rows.append(SweepRow(name, changed, metrics, _data(state, f"reports/metrics/train/{method}.json", read)))
    return rows
