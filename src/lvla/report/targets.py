"""The project's targets for the base and for post-training, each checked per split from the run's numbers.

The paper's findings are the verdict (``lvla.report.summary``); these are the bars set for this
reproduction: a base that flies (NL task success and collisions), and a Stage 2 whose gain over STL-SFT and
over the base is large and decided (paired intervals), that keeps the base's task and safety, and that reads
the formula (the conditioning gap). A target that needs a paired comparison the run did not make (params
``report.comparisons``) is reported as not computed, never as met.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

import pandas as pd

from lvla.report.conditioning import COLUMNS as GAP_COLUMNS
from lvla.report.summary import highest_stl_sat
from lvla.report.tables import SPLIT_NAMES, SPLITS, method_name

BASE_TASK = 85.0  # %: NL task success the base must reach on every split
BASE_COLLISIONS = 10.0  # %: collision rate it must stay under
GAIN_OVER_SFT = 10.0  # points of STL Sat, Logic-VLA − STL-SFT, with the paired interval excluding zero
GAIN_OVER_BASE = 20.0  # points of STL Sat, Logic-VLA − base
TASK_KEPT = 3.0  # points: Logic-VLA's NL task success at most this below the base's
COLLISIONS_KEPT = 3.0  # points: Logic-VLA's collision rate at most the base's plus this
GAP = 10.0  # points: Logic-VLA's own − swapped φ STL Sat, with its interval excluding zero
HALF_WIDTH = 8.0  # points: the paired interval of Logic-VLA − STL-SFT, half its width


@dataclass(frozen=True)
class Check:
    """One target on one split: whether it is met and the number it rests on (None: not computed)."""

    met: bool | None
    shown: str


Rule = Callable[[str], Check]


def _paired(paired: Mapping, a: str, b: str, split: str) -> Mapping | None:
    return paired.get(f"{a}_vs_{b}", {}).get(split)


def _missing(a: str, b: str) -> Check:
    return Check(None, f"not computed: add [{a}, {b}] to report.comparisons")


def _gain(paired: Mapping, b: str, bar: float, decided: bool) -> Rule:
    def rule(split: str) -> Check:
        d = _paired(paired, "logic_vla", b, split)
        if d is None:
            return _missing("logic_vla", b)
        ok = d["difference"] >= bar and (not decided or d["ci"][0] > 0)
        return Check(ok, f"{d['difference']:+.1f} [{d['ci'][0]:+.1f}, {d['ci'][1]:+.1f}]")

    return rule


def _half_width(paired: Mapping) -> Rule:
    def rule(split: str) -> Check:
        d = _paired(paired, "logic_vla", "stl_sft", split)
        if d is None:
            return _missing("logic_vla", "stl_sft")
        half = (d["ci"][1] - d["ci"][0]) / 2
        return Check(half <= HALF_WIDTH, f"{half:.1f}")

    return rule


def _gap(conditioning: pd.DataFrame) -> Rule:
    change, low, high = GAP_COLUMNS[2], GAP_COLUMNS[3], GAP_COLUMNS[4]

    def rule(split: str) -> Check:
        key = (SPLIT_NAMES[split], method_name("logic_vla"))
        if key not in conditioning.index:
            return Check(None, "not computed")
        row = conditioning.loc[key]
        ok = row[change] >= GAP and row[low] > 0
        return Check(bool(ok), f"{row[change]:+.1f} [{row[low]:+.1f}, {row[high]:+.1f}]")

    return rule


def _highest(metrics: Mapping) -> Rule:
    def rule(split: str) -> Check:
        if split == "seen":
            return Check(None, "–")  # the target is on the Unseen splits only
        best = highest_stl_sat(metrics, split)
        lv = metrics["logic_vla"][split]["stl_sat"]
        return Check(best == "logic_vla", f"{lv:.1f} vs {method_name(best)} {metrics[best][split]['stl_sat']:.1f}")

    return rule


def _rate(
    metrics: Mapping, method: str, rate: str, ok: Callable[[float, Mapping], bool], against_base: bool = False
) -> Rule:
    def rule(split: str) -> Check:
        value, base = metrics[method][split][rate], metrics["base"][split][rate]
        shown = f"{value:.1f}; base {base:.1f}" if against_base else f"{value:.1f}"
        return Check(ok(value, metrics["base"][split]), shown)

    return rule


def target_rules(metrics: Mapping, paired: Mapping, conditioning: pd.DataFrame) -> list[tuple[str, Rule]]:
    """(target, rule) in the order the report lists them."""
    return [
        (f"base NL task ≥ {BASE_TASK:.0f} %", _rate(metrics, "base", "nl_task", lambda v, _: v >= BASE_TASK)),
        (
            f"base collisions ≤ {BASE_COLLISIONS:.0f} %",
            _rate(metrics, "base", "collision", lambda v, _: v <= BASE_COLLISIONS),
        ),
        (
            f"Logic-VLA − STL-SFT STL Sat ≥ +{GAIN_OVER_SFT:.0f}, interval above 0",
            _gain(paired, "stl_sft", GAIN_OVER_SFT, True),
        ),
        (f"Logic-VLA − base STL Sat ≥ +{GAIN_OVER_BASE:.0f}", _gain(paired, "base", GAIN_OVER_BASE, False)),
        ("Logic-VLA the highest STL Sat of the five (Unseen splits)", _highest(metrics)),
        (
            f"Logic-VLA NL task ≥ base − {TASK_KEPT:.0f}",
            _rate(metrics, "logic_vla", "nl_task", lambda v, b: v >= b["nl_task"] - TASK_KEPT, True),
        ),
        (
            f"Logic-VLA collisions ≤ base + {COLLISIONS_KEPT:.0f}",
            _rate(metrics, "logic_vla", "collision", lambda v, b: v <= b["collision"] + COLLISIONS_KEPT, True),
        ),
        (f"Logic-VLA conditioning gap ≥ +{GAP:.0f}, interval above 0", _gap(conditioning)),
        (f"paired half-width of Logic-VLA − STL-SFT ≤ {HALF_WIDTH:.0f}", _half_width(paired)),
    ]


def _cell(check: Check) -> str:
    if check.met is None:
        return check.shown
    return f"{'met' if check.met else '**missed**'} ({check.shown})"


def targets_markdown(metrics: Mapping, paired: Mapping, conditioning: pd.DataFrame) -> str:
    """The targets as a table (one row each, one column per split) and a count of those met."""
    rows = [(name, [rule(split) for split in SPLITS]) for name, rule in target_rules(metrics, paired, conditioning)]
    lines = ["| target | " + " | ".join(SPLIT_NAMES[s] for s in SPLITS) + " |", "|---|" + "---|" * len(SPLITS)]
    lines += [f"| {name} | " + " | ".join(_cell(c) for c in checks) + " |" for name, checks in rows]
    decided = [c for _, checks in rows for c in checks if c.met is not None]
    met = sum(c.met for c in decided)
    return "\n".join(lines) + f"\n\n{met} of {len(decided)} checks met.\n"
