"""NL task of a screen's Logic-VLA with each entry's own formula against the same entries flown with another
formula of the split (the swapped twins), beside its STL-SFT's: is the task lost to the formula or to the flight?
Usage (the screens' rollouts are not committed: 600 kB each): python own_vs_swapped.py /tmp/screens NAME..."""

import sys
from pathlib import Path

import pandas as pd


def row(root: Path, name: str) -> str:
    own = pd.read_parquet(root / name / "rollouts_logic_vla.parquet")
    swapped = pd.read_parquet(root / name / "swapped_logic_vla.parquet")
    sft = pd.read_parquet(root / name / "rollouts_stl_sft.parquet")
    pct = lambda s: f"{100 * s.mean():.1f}"  # noqa: E731
    both = lambda r: r.nl_task.astype(bool) & r.stl_sat.astype(bool)  # noqa: E731
    return (
        f"| `{name}` | {pct(own.nl_task)} | {pct(swapped.nl_task)} | {pct(sft.nl_task)} | {pct(both(own))} | "
        f"{pct(both(sft))} |"
    )


if __name__ == "__main__":
    root = Path(sys.argv[1])
    print("| screen | NL task, own φ | NL task, swapped φ | STL-SFT NL task | NL task and STL Sat | STL-SFT's |")
    print("|---|---|---|---|---|---|")
    for name in sys.argv[2:]:
        print(row(root, name))
