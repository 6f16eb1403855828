"""python msum.py NAME[:BASE_ROLLOUTS]... : per training seed and mean, Seen STL-SFT rows of multi-seed screens in /tmp/g44."""
import json, sys
from pathlib import Path
import numpy as np
import pandas as pd
from lvla.evaluate.metrics import paired_difference
S = Path("/tmp/g44")
DEFAULT_BASE = "/tmp/screens/base_seen_rollouts.parquet"
def f(d): return f"{d['difference']:+.1f} [{d['ci'][0]:+.1f}, {d['ci'][1]:+.1f}]"
print("| screen | seed | NL task | STL Sat | coll. | conditioning gap [95 %] | STL-SFT − base [95 %] | NL and Sat |")
print("|---|---|---|---|---|---|---|---|")
for arg in sys.argv[1:]:
    name, _, base = arg.partition(":")
    b = pd.read_parquet(base or DEFAULT_BASE)
    rows = []
    for d in sorted((S / name).glob("seed*")):
        j = d / "summary_stl_sft.json"
        if not j.exists():
            j = next(d.glob("summary_*.json"), None)
            if j is None: continue
        s = json.loads(j.read_text())["seen"]
        r = pd.read_parquet(d / j.name.replace("summary", "rollouts").replace(".json", ".parquet"))
        pb = paired_difference(r, b, 0, "stl_sat", 2000, 0.95)
        both = 100 * (r.nl_task & r.stl_sat).mean()
        rows.append((s["nl_task"], s["stl_sat"], s["collision"], s["conditioning_gap"]["difference"], pb["difference"], both))
        print(f"| {name} | {d.name[4:]} | {s['nl_task']:.1f} | {s['stl_sat']:.1f} | {s['collision']:.1f} | {f(s['conditioning_gap'])} | {f(pb)} | {both:.1f} |")
    if len(rows) > 1:
        m = np.mean(rows, axis=0)
        print(f"| **{name}** | mean of {len(rows)} | **{m[0]:.1f}** | **{m[1]:.1f}** | {m[2]:.1f} | **{m[3]:+.1f}** | **{m[4]:+.1f}** | {m[5]:.1f} |")
