"""The paper's tables from our evaluation metrics, each also beside the paper's printed numbers.

Every table is a :class:`Table`: a frame of our numbers, and a side-by-side frame with, for each
of our columns, ``ours``, ``paper`` and ``diff`` (ours − paper). :func:`write_table` writes both
as Markdown, LaTeX and CSV. Which method fills which row is fixed here, named as in the paper.
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from lvla.artifacts import atomic_path

SPLITS = ("seen", "unseen_parameter", "unseen_structure")
SPLIT_NAMES = {"seen": "Seen", "unseen_parameter": "Unseen Parameter", "unseen_structure": "Unseen Structure"}
MAIN_METHODS = ("base", "stl_sft", "smooth_1x", "smooth_2x", "logic_vla")
METHOD_NAMES = {
    "base": "π0.5 (base)",
    "stl_sft": "STL-SFT",
    "smooth_1x": "Smooth 1×",
    "smooth_2x": "Smooth 2×",
    "logic_vla": "Logic-VLA",
    "sft_random_encoder": "STL-SFT, random encoder",
    "prompt_sft": "STL-SFT, text prompt",
    "prompt_logic_vla": "Logic-VLA, text prompt",
    "action_expert_sft": "STL-SFT, action expert",
    "action_expert_logic_vla": "Logic-VLA, action expert",
    "base_scratch": "π0.5 (base), first phase",
}
REPLICA = re.compile(r"^(?P<method>.+)_seed(?P<seed>[0-9]+)$")  # <method>_seed<k>: the method at training seed k


def method_name(method: str) -> str:
    """The paper's name of ``method``; a training replica ``<m>_seed<k>`` (the same settings under another key, so
    another derived training seed; profiles/seeds.yaml) is named after ``<m>``."""
    replica = REPLICA.match(method)
    if replica and replica["method"] in METHOD_NAMES:
        return f"{METHOD_NAMES[replica['method']]}, training seed {replica['seed']}"
    return METHOD_NAMES.get(method, method)


MAIN_COLUMNS = ("stl_sat", "rho_mean", "rho_std", "rho_min", "nl_task")
COLUMN_NAMES = {
    "stl_sat": "STL Sat (%)",
    "rho_mean": "ρ mean",
    "rho_std": "ρ std",
    "rho_min": "ρ_min",
    "nl_task": "NL Task (%)",
    "collision": "Collision (%)",
    "safe": "Safe (%)",
}
# Ablations: (results.json key, title, {paper row: our method}), on the Seen and Unseen Parameter splits.
ABLATIONS = (
    (
        "ablation_encoder_init",
        "Encoder initialisation (STL-SFT)",
        {"random": "sft_random_encoder", "semantic_pretrain": "stl_sft"},
    ),
    (
        "ablation_text_prompt",
        "Text prompt vs graph encoder (two stages)",
        {"text_prompt": "prompt_logic_vla", "graph_encoder": "logic_vla"},
    ),
    (
        "ablation_conditioning_location",
        "Conditioning location (two stages)",
        {"action_expert": "action_expert_logic_vla", "vision_language": "logic_vla"},
    ),
)
ABLATION_SPLITS = ("seen", "unseen_parameter")


@dataclass(frozen=True)
class Table:
    name: str  # file stem
    title: str
    ours: pd.DataFrame  # index: row labels; columns: metric labels
    side_by_side: pd.DataFrame  # columns: (metric, ours | paper | diff)


def _side_by_side(ours: pd.DataFrame, paper: pd.DataFrame) -> pd.DataFrame:
    parts = {}
    for column in ours.columns:
        parts[(column, "ours")] = ours[column]
        parts[(column, "paper")] = paper[column].reindex(ours.index)
        parts[(column, "diff")] = ours[column] - parts[(column, "paper")]
    return pd.DataFrame(parts, index=ours.index)


def _require(metrics: Mapping[str, Mapping], method: str, split: str) -> Mapping:
    if method not in metrics:
        raise KeyError(f"no evaluation metrics for method {method!r}; run `dvc repro eval@{method}`")
    if split not in metrics[method]:
        raise KeyError(
            f"method {method!r} has no {split!r} rollouts; check curate.entries and rerun `dvc repro eval@{method}`"
        )
    return metrics[method][split]


def _split_table(
    name: str,
    title: str,
    metrics: Mapping,
    paper_splits: Mapping,
    methods: Sequence[str],
    columns: Sequence[str],
    paper_columns: Sequence[str],
) -> Table:
    rows, paper_rows, index = [], [], []
    for split in SPLITS:
        for method in methods:
            m = _require(metrics, method, split)
            rows.append([m[c] for c in columns])
            printed = dict(zip(paper_columns, paper_splits[split][method], strict=True))
            paper_rows.append([printed.get(c, np.nan) for c in columns])
            index.append((SPLIT_NAMES[split], METHOD_NAMES[method]))
    labels = [COLUMN_NAMES[c] for c in columns]
    idx = pd.MultiIndex.from_tuples(index, names=["split", "method"])
    ours, paper = pd.DataFrame(rows, idx, labels), pd.DataFrame(paper_rows, idx, labels)
    return Table(name, title, ours, _side_by_side(ours, paper))


def main_table(metrics: Mapping, paper: Mapping) -> Table:
    """Table I: STL Sat, ρ mean ± std, ρ_min, NL Task per split for the five compared methods."""
    p = paper["main_results"]
    return _split_table(
        "table1_main", "Table I: main results", metrics, p["splits"], MAIN_METHODS, MAIN_COLUMNS, p["columns"]
    )


def safety_table(metrics: Mapping, paper: Mapping) -> Table:
    """Collision and safe rates per split (safe: the NL task completed without any collision)."""
    p = paper["safety"]
    return _split_table(
        "table_safety", "Safety", metrics, p["splits"], MAIN_METHODS, ("collision", "safe"), p["columns"]
    )


def ablation_tables(metrics: Mapping, paper: Mapping) -> list[Table]:
    """The three ablations: STL Sat and NL Task on Seen and Unseen Parameter."""
    tables = []
    for key, title, rows in ABLATIONS:
        p = paper[key]
        ours, theirs, index = [], [], []
        for split in ABLATION_SPLITS:
            for paper_row, method in rows.items():
                m = _require(metrics, method, split)
                ours.append([m[c] for c in p["columns"]])
                theirs.append(p[split][paper_row])
                index.append((SPLIT_NAMES[split], f"{paper_row} ({method})"))
        idx = pd.MultiIndex.from_tuples(index, names=["split", "variant"])
        labels = [COLUMN_NAMES[c] for c in p["columns"]]
        frame, printed = pd.DataFrame(ours, idx, labels), pd.DataFrame(theirs, idx, labels)
        tables.append(Table(key, f"Ablation: {title}", frame, _side_by_side(frame, printed)))
    return tables


def dataset_table(ours: Mapping[str, float], paper: Mapping) -> Table:
    """Dataset counts, ours vs the paper's (keys of the paper's ``dataset_counts``)."""
    printed = dict(paper["dataset_counts"])
    for split, n in printed.pop("eval_entries").items():
        printed[f"eval_entries_{split}"] = n
    keys = [k for k in printed if k in ours]
    frame = pd.DataFrame({"count": [float(ours[k]) for k in keys]}, index=pd.Index(keys, name="quantity"))
    theirs = pd.DataFrame({"count": [float(printed[k]) for k in keys]}, index=frame.index)
    return Table("table_dataset", "Dataset counts", frame, _side_by_side(frame, theirs))


def _flat_columns(frame: pd.DataFrame) -> pd.DataFrame:
    out = frame.copy()
    if isinstance(out.columns, pd.MultiIndex):
        out.columns = [" ".join(c) for c in out.columns]
    return out.reset_index()


def _cell(value: object) -> str:
    if isinstance(value, (float, np.floating)):
        return "–" if np.isnan(value) else f"{value:.2f}"
    return str(value)


def markdown(frame: pd.DataFrame) -> str:
    flat = _flat_columns(frame)
    lines = ["| " + " | ".join(map(str, flat.columns)) + " |", "|" + "---|" * len(flat.columns)]
    lines += ["| " + " | ".join(_cell(v) for v in row) + " |" for row in flat.itertuples(index=False)]
    return "\n".join(lines) + "\n"


def latex(frame: pd.DataFrame, caption: str) -> str:
    flat = _flat_columns(frame)
    escape = lambda s: str(s).replace("%", r"\%").replace("_", r"\_").replace("×", r"$\times$")  # noqa: E731
    head = " & ".join(escape(c) for c in flat.columns) + r" \\"
    body = [" & ".join(escape(_cell(v)) for v in row) + r" \\" for row in flat.itertuples(index=False)]
    return "\n".join(
        [
            r"\begin{table}[t]",
            r"\centering",
            rf"\caption{{{escape(caption)}}}",
            r"\begin{tabular}{" + "l" * 2 + "r" * (len(flat.columns) - 2) + "}",
            r"\toprule",
            head,
            r"\midrule",
            *body,
            r"\bottomrule",
            r"\end{tabular}",
            r"\end{table}",
            "",
        ]
    )


def write_text(text: str, path: Path) -> None:
    """``text`` to ``path`` atomically (a failed write leaves the previous file)."""
    with atomic_path(path) as tmp:
        tmp.write_text(text)


def write_table(table: Table, folder: Path) -> list[Path]:
    """``<name>.{md,tex,csv}`` and ``<name>_vs_paper.{md,tex,csv}`` under ``folder``."""
    written = []
    versions = (
        ("", table.ours, table.title),
        ("_vs_paper", table.side_by_side, f"{table.title}: ours, the paper's, difference"),
    )
    for suffix, frame, title in versions:
        stem = folder / f"{table.name}{suffix}"
        write_text(f"**{title}**\n\n" + markdown(frame), stem.with_suffix(".md"))
        write_text(latex(frame, title), stem.with_suffix(".tex"))
        write_text(_flat_columns(frame).to_csv(index=False, float_format="%.4f"), stem.with_suffix(".csv"))
        written += [stem.with_suffix(s) for s in (".md", ".tex", ".csv")]
    return written
