"""python sum.py NAME... : Seen rows of eval-only guidance screens in /tmp/g44."""
import json, sys
from pathlib import Path
import pandas as pd
from lvla.evaluate.metrics import paired_difference
S = Path("/tmp/g44")
BASE = Path("/tmp/screens/base_seen_rollouts.parquet")
SFT = S / "sft_w1/rollouts_stl_sft.parquet"
def f(d): return f"{d['difference']:+.1f} [{d['ci'][0]:+.1f}, {d['ci'][1]:+.1f}] ({d['a_only']} vs {d['b_only']})"
print("| screen | NL | Sat | coll | gap | − base | − STL-SFT(w1) | NL&Sat | wall |")
print("|---|---|---|---|---|---|---|---|---|")
for n in sys.argv[1:]:
    d = S / n
    for j in d.glob("summary_*.json"):
        m = j.stem[8:]
        s = json.loads(j.read_text())["seen"]
        r = pd.read_parquet(d / f"rollouts_{m}.parquet")
        pb = paired_difference(r, pd.read_parquet(BASE), 0, "stl_sat", 2000, 0.95)
        ps = paired_difference(r, pd.read_parquet(SFT), 0, "stl_sat", 2000, 0.95)
        both = 100 * (r.nl_task & r.stl_sat).mean()
        w = (d / "wall.log").read_text().strip() if (d / "wall.log").exists() else ""
        print(f"| {n} | {s['nl_task']:.1f} | {s['stl_sat']:.1f} | {s['collision']:.1f} | {f(s['conditioning_gap'])} | {f(pb)} | {f(ps)} | {both:.1f} | {w} |")
