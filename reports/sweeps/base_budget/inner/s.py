import json, sys
for p in sys.argv[1:]:
    try: s = json.load(open(p + "/summary.json"))["seen"]
    except Exception as e: print(p, "-"); continue
    print(f"{p:40s} NL {s['nl_task']:5.1f} [{s['nl_task_ci'][0]:.1f},{s['nl_task_ci'][1]:.1f}] coll {s['collision']:4.1f} Sat {s['stl_sat']:5.1f} n {s['rollouts']}")
