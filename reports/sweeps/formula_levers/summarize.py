"""Markdown rows for screens: python summarize.py NAME... (Seen only; baseline rollouts in /tmp/screens/base_run)."""
import json, sys
from pathlib import Path
import pandas as pd
from lvla.evaluate.metrics import paired_difference

S = Path("/tmp/screens")


def fmt_pd(d):
    return f"{d['difference']:+.1f} [{d['ci'][0]:+.1f}, {d['ci'][1]:+.1f}] ({d['a_only']} vs {d['b_only']}, p {d['mcnemar_p']:.3g})"


def probe(path):
    if not path.exists():
        return "-"
    lines = [l.strip() for l in path.read_text().splitlines() if "formula" in l and "|Δ" in l]
    return "; ".join(lines) or "-"


def row(name):
    d = S / name
    out = []
    for m in ("stl_sft", "logic_vla"):
        f = d / f"summary_{m}.json"
        if not f.exists():
            continue
        s = json.loads(f.read_text())["seen"]
        out.append(f"| {name} | {m} | {s['nl_task']:.1f} | {s['stl_sat']:.1f} | {s['collision']:.1f} | {fmt_pd(s['conditioning_gap'])} | {probe(d / f'probe_{m}.log')} |")
    if (d / "rollouts_logic_vla.parquet").exists():
        a = pd.read_parquet(d / "rollouts_logic_vla.parquet")
        for ref, path in (("stl_sft", d / "rollouts_stl_sft.parquet"), ("base", S / "base_seen_rollouts.parquet")):
            if path.exists():
                p = paired_difference(a, pd.read_parquet(path), 0, "stl_sat", 2000, 0.95)
                out.append(f"| {name} | logic_vla − {ref} | | | | {fmt_pd(p)} | |")
    cur = d / "curate.log"
    if cur.exists():
        out.append(f"<!-- {name} curate: {cur.read_text().strip().splitlines()[-1][:300]} ; {(d / 'wall.log').read_text().strip() if (d / 'wall.log').exists() else ''} -->")
    return "\n".join(out)


print("| screen | method | NL task | STL Sat | coll. | gap / paired diff [95 %] | τ=0 probe |")
print("|---|---|---|---|---|---|---|")
for n in sys.argv[1:]:
    print(row(n))
