"""Training-seed spread of the Seen screen, and guidance's paired effect per seed (reads /tmp/g44)."""
import json
from pathlib import Path
import pandas as pd
from lvla.evaluate.metrics import paired_difference
S = Path("/tmp/g44")
RUNS = {  # seed label: {w: directory with summary/rollouts}
    "1 (the run's)": {1.0: S / "sft_w1", 2.0: S / "sft_w2", 3.0: S / "sft_w3"},
    "1′ (stream shifted)": {1.0: S / "d0/w1.0", 3.0: S / "d0w3"},
    "2": {1.0: S / "seed2/w1.0", 3.0: S / "seed2/w3.0"},
    "3": {1.0: S / "seed3/w1.0", 3.0: S / "seed3/w3.0"},
}
def load(d):
    j = next(d.glob("summary_*.json")); m = j.stem[8:]
    return json.loads(j.read_text())["seen"], pd.read_parquet(d / f"rollouts_{m}.parquet")
def f(d): return f"{d['difference']:+.1f} [{d['ci'][0]:+.1f}, {d['ci'][1]:+.1f}]"
print("| training seed | w | NL task | STL Sat | coll. | conditioning gap [95 %] | Sat, w − 1 [95 %] | NL, w − 1 [95 %] |")
print("|---|---|---|---|---|---|---|---|")
for name, ws in RUNS.items():
    if not (ws[1.0]).exists(): continue
    s1, r1 = load(ws[1.0])
    for w, d in ws.items():
        if not d.exists(): continue
        s, r = load(d)
        ds = "–" if w == 1.0 else f(paired_difference(r, r1, 0, "stl_sat", 2000, 0.95))
        dn = "–" if w == 1.0 else f(paired_difference(r, r1, 0, "nl_task", 2000, 0.95))
        print(f"| {name} | {w:g} | {s['nl_task']:.1f} | {s['stl_sat']:.1f} | {s['collision']:.1f} | {f(s['conditioning_gap'])} | {ds} | {dn} |")
