"""python lsum.py LOGIC_NAME SFT_NAME BASE_ROLLOUTS : per seed, Logic-VLA rows with − STL-SFT (same seed) and − base."""
import json, sys
from pathlib import Path
import numpy as np, pandas as pd
from lvla.evaluate.metrics import paired_difference
S = Path("/tmp/g44"); L, F, B = sys.argv[1], sys.argv[2], pd.read_parquet(sys.argv[3])
def f(d): return f"{d['difference']:+.1f} [{d['ci'][0]:+.1f}, {d['ci'][1]:+.1f}]"
print("| screen | seed | NL task | STL Sat | coll. | conditioning gap [95 %] | Logic − STL-SFT [95 %] | Logic − base [95 %] |")
print("|---|---|---|---|---|---|---|---|")
rows = []
for d in sorted((S / L).glob("seed*")):
    j = d / "summary_logic_vla.json"
    if not j.exists(): continue
    s = json.loads(j.read_text())["seen"]; r = pd.read_parquet(d / "rollouts_logic_vla.parquet")
    sft = pd.read_parquet(S / F / d.name / "rollouts_stl_sft.parquet")
    a, b = paired_difference(r, sft, 0, "stl_sat", 2000, 0.95), paired_difference(r, B, 0, "stl_sat", 2000, 0.95)
    rows.append((s["nl_task"], s["stl_sat"], s["collision"], s["conditioning_gap"]["difference"], a["difference"], b["difference"]))
    print(f"| {L} | {d.name[4:]} | {s['nl_task']:.1f} | {s['stl_sat']:.1f} | {s['collision']:.1f} | {f(s['conditioning_gap'])} | {f(a)} | {f(b)} |")
if len(rows) > 1:
    m = np.mean(rows, axis=0)
    print(f"| **{L}** | mean of {len(rows)} | **{m[0]:.1f}** | **{m[1]:.1f}** | {m[2]:.1f} | **{m[3]:+.1f}** | **{m[4]:+.1f}** | **{m[5]:+.1f}** |")
