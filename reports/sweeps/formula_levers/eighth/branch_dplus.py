"""At each shared observation (a family's members that share samples up to step w), the D⁺ labels:
several chunks → the context alone cannot decide; of those samples, the share whose formula labels only
its own chunk there (φ decides) against one that labels several (ambiguous under φ too)."""
import numpy as np, pandas as pd, pyarrow.parquet as pq, sys
from collections import defaultdict
root = sys.argv[1] if len(sys.argv) > 1 else "artifacts"
K = 40
t = pq.read_table(f"{root}/crate/trajectories.parquet", columns=["traj_id","env_id","task_id","route","timing","draw","branch","branch_time"]).to_pandas()
t["fam"] = t.groupby(["env_id","task_id","route","timing","draw"]).ngroup()
t["div"] = np.rint(t.branch_time * 10).astype(int)
d = pq.read_table(f"{root}/curate/demos.parquet").to_pandas().explode("window_starts").rename(columns={"window_starts":"w"})
d["w"] = d.w.astype(int)
d = d.merge(t[["traj_id","fam","branch","div"]], on="traj_id")
info = t.set_index("traj_id")[["fam","branch","div"]]
members = t.groupby("fam")
total = len(d); multi = 0; decides = 0
for fam, g in d.groupby("fam"):
    fam_members = members.get_group(fam)
    if len(fam_members) < 2:
        continue
    for w, gw in g.groupby("w"):
        # members present at w, and the classes of members sharing the observation at w
        par = fam_members[fam_members.branch == 0]
        for _, row in gw.iterrows():
            me = row
            def shares(o):
                if o.branch == me.branch: return True
                s = o["div"] if me.branch == 0 else (me["div"] if o.branch == 0 else min(me["div"], o["div"]))
                return w <= s
            sib = gw[gw.apply(shares, axis=1) & (gw.traj_id != me.traj_id)]
            # a sibling's chunk differs when its shared history ends inside the chunk
            def differs(o):
                s = o["div"] if me.branch == 0 else (me["div"] if o.branch == 0 else min(me["div"], o["div"]))
                return w + K > s
            other = sib[sib.apply(differs, axis=1)] if len(sib) else sib
            if not len(other): continue
            multi += 1
            if not (other.formula_id == me.formula_id).any(): decides += 1
print(f"D+ samples {total}; at an observation whose D+ labels hold another chunk: {multi} ({multi/total:.1%}); "
      f"of them, only their own chunk under their formula (φ decides): {decides} ({decides/total:.1%} of D+)")
