"""The learning-curve table of a screen's Stage 2 (curve2.sh's summaries): NL task, STL Sat, collisions and the
conditioning gap per snapshot. Usage: python curve_table.py reports/sweeps/formula_levers/s2_fw50_curve"""

import json
import sys
from pathlib import Path

print("| Stage-2 step | NL task | STL Sat | coll. | gap [95 %] (own only vs swapped only) |")
print("|---|---|---|---|---|")
for f in sorted(Path(sys.argv[1]).glob("step_*_summary.json")):
    s = json.loads(f.read_text())["seen"]
    g = s["conditioning_gap"]
    print(
        f"| {int(f.name.split('_')[1])} | {s['nl_task']:.1f} | {s['stl_sat']:.1f} | {s['collision']:.1f} | "
        f"{g['difference']:+.1f} [{g['ci'][0]:+.1f}, {g['ci'][1]:+.1f}] ({g['a_only']} vs {g['b_only']}) |"
    )
