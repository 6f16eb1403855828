"""One line per screen directory: the Seen summary eval wrote (NL task with its interval, collisions, STL Sat)."""

import json
import sys
from pathlib import Path

for d in sys.argv[1:]:
    path = Path(d) / "summary.json"
    if not path.is_file():
        print(d, "-")
        continue
    s = json.loads(path.read_text())["seen"]
    lo, hi = s["nl_task_ci"]
    print(
        f"{d:40s} NL {s['nl_task']:5.1f} [{lo:.1f},{hi:.1f}] coll {s['collision']:4.1f} "
        f"Sat {s['stl_sat']:5.1f} n {s['rollouts']}"
    )
