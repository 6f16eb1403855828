"""φ-targeted branches for every template of the bank (tenth sitting; the ninth's `targeted_premise.py` took only
the 80 single-predicate formulas, none of which is a Seen entry's template).

A formula of the fragment (predicates, ∧, ∨, F, G) holds if a set of *interval requirements* does, each "π at
every step of [lo, hi]": π itself over [t, t]; ψ₁ ∧ ψ₂ both sets; ψ₁ ∨ ψ₂ either; G_[a,b] ψ shifts ψ's
intervals' ends by a and b; F_[a,b] ψ picks one witness offset d ∈ {a, (a+b)/2, b} for all of ψ's. Every
alternative is a sufficient condition (an under-approximation of the satisfying set, as the MILP encodings of STL
planning use). From a parent's rendered step t_b, a branch draw takes the training formulas the parent violates
(ρ ≤ −0.05) in random order and their alternatives, and plans the first whose requirements it can meet: the
flown part of each interval (before t_b) must already hold on the parent, the rest tightens the box of every
segment overlapping it (the last segment's for the hover after the flight ends, whose held position is its end
point), and the moving-start QP of the eighth patch solves the tightened corridor; the convex hull then certifies
π over each constrained segment. Every planned branch is checked with the exact monitor.

PYTHONPATH=/tmp/s45/src python targeted_any.py N TRIES   (the eighth patch's worktree and artifacts; N tasks;
the corridor, QP and splice are the ninth sitting's `targeted_premise.py`'s)
"""

import sys
from collections import Counter
from pathlib import Path

import numpy as np
import pyarrow.parquet as pq

from lvla import config
from lvla.crate import branch as B
from lvla.crate import plan as P
from lvla.crate.generate import generate, instance_for
from lvla.scenes.tables import read_scenes
from lvla.sim.episode import held
from lvla.stl.parser import parse
from lvla.stl.robustness import robustness
from lvla.stl.syntax import Always, And, Eventually, Or, Predicate

sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "ninth"))
from targeted_premise import corridor, solve, spliced  # noqa: E402  (the ninth planner's corridor, QP and splice)

A = Path("/tmp/s45/artifacts")
N = int(sys.argv[1]) if len(sys.argv) > 1 else 6
TRIES = int(sys.argv[2]) if len(sys.argv) > 2 else 40
params = config.load("/tmp/params.s45.orig.yaml", "/work/main/reports/sweeps/formula_levers/eighth/overlays/br2.yaml")
bank = pq.read_table(A / "formulas/bank.parquet").to_pandas()
train = bank[bank.split == "train"].reset_index(drop=True)
TREES = [parse(t) for t in train.text]
AX = {"x": 0, "y": 1, "z": 2}
MARGIN, STEPS = 0.05, 301
counts, rows = Counter(), []  # status of every draw; (ρ, separation at 1-4 s, template) of each planned branch


def alternatives(f, lo: int = 0, hi: int = 0) -> list[list[tuple[Predicate, int, int]]]:
    """Sufficient interval requirements for ``f`` to hold at every step of [lo, hi]."""
    if isinstance(f, Predicate):
        return [[(f, lo, hi)]]
    if isinstance(f, And):
        return [r + s for r in alternatives(f.left, lo, hi) for s in alternatives(f.right, lo, hi)]
    if isinstance(f, Or):
        return alternatives(f.left, lo, hi) + alternatives(f.right, lo, hi)
    if isinstance(f, Always):
        return alternatives(f.child, lo + f.a, hi + f.b)
    if isinstance(f, Eventually):
        offsets = sorted({f.a, (f.a + f.b) // 2, f.b})
        return [r for d in offsets for r in alternatives(f.child, lo + d, hi + d)]
    raise TypeError(f"unsupported node {type(f).__name__}")


def tightened(boxes, reqs, k, s0, s1, rate_hz, flown):
    """The segments' boxes with every requirement's unflown part imposed, or a failure status."""
    boxes = boxes.copy()
    for pred, lo, hi in reqs:
        ax, c = AX[pred.signal], pred.threshold
        past = flown[lo : min(hi, k) + 1, ax] if lo <= k else np.zeros(0)
        ok = past <= c - MARGIN if pred.op == "<=" else past >= c + MARGIN
        if not ok.all():
            return None, "flown_part_violates"
        if hi <= k:
            continue
        t_lo, t_hi = max(lo, k) / rate_hz, hi / rate_hz
        segs = np.flatnonzero((s1 > t_lo) & (s0 < t_hi))
        if t_hi >= s1[-1]:
            segs = np.union1d(segs, [len(s1) - 1])  # the hover holds the last segment's end point
        for sg in segs:
            if pred.op == "<=":
                boxes[sg, 1, ax] = min(boxes[sg, 1, ax], c - MARGIN)
            else:
                boxes[sg, 0, ax] = max(boxes[sg, 0, ax], c + MARGIN)
    if (boxes[:, 0] > boxes[:, 1]).any():
        return None, "box_empty"
    return boxes, "ok"


def targeted(problem, spec, qp, sigma, rate_hz, t_max, seed, branch):
    parent, rng = problem.parent, np.random.default_rng(seed)
    steps = B.branch_steps(parent, spec.every)
    if len(steps) == 0:
        return None, "none"
    k = int(rng.choice(steps))
    ep = held(parent.position, STEPS)
    rho = robustness(TREES, ep[None])[0]
    cand = np.flatnonzero(rho <= -MARGIN)
    cor = corridor(problem, spec, sigma, rate_hz, t_max, rng, k)
    if cor is None:
        return None, "timing"
    last, tries = "no_formula", 0
    for i in rng.permutation(cand):
        alts = alternatives(TREES[int(i)])
        for j in rng.permutation(len(alts)):
            boxes, last = tightened(problem.boxes[cor.q :], alts[j], k, cor.s0, cor.s1, rate_hz, ep)
            if boxes is None:
                continue
            tries += 1
            try:
                ctrl, last = solve(cor, boxes, qp, parent, k)
            except ValueError:
                last = "target_misses_box"
                continue
            if ctrl is not None:
                br, r, d = spliced(cor, ctrl, parent, k, TREES[int(i)], ep, rate_hz, seed, branch)
                rows.append((r, d, train.template[int(i)]))
                return br, "solved"
            if tries >= TRIES:
                return None, last
    return None, last


def recorded(*a, **k):
    out = targeted(*a, **k)
    counts["status_" + out[1]] += 1
    return out


def planned(n):
    """Every CRATE trajectory of the first ``n`` tasks, with targeted branches in place of the random ones."""
    P.plan_branch = recorded
    scenes = read_scenes(A / "scenes/envs.parquet", A / "scenes/tasks.parquet")
    insts = [instance_for(scenes.warehouses[t.env_id], t) for t in list(scenes.tasks.values())[:n]]
    cfg = P.CrateConfig.from_params(params.crate, params.rate_hz)
    trajs, _ = generate(insts, cfg, params.seed, runner="threads", workers=1)
    return trajs


def report() -> None:
    print("branches planned", len(rows), dict(counts))
    if not rows:
        return
    r = np.array([x[0] for x in rows])
    d = np.array([x[1] for x in rows])
    print(
        f"branch satisfies φ (ρ >= 0.05): {100 * (r >= 0.05).mean():.1f} %,"
        f" ρ >= 0: {100 * (r >= 0).mean():.1f} % of {len(r)}"
    )
    templates = Counter(x[2] for x in rows)
    print(f"{len(templates)} templates, the most planned:", templates.most_common(12))
    print(
        "separation from parent, median at 1/2/3/4 s:",
        np.round(np.median(d, axis=0), 2),
        "q90",
        np.round(np.quantile(d, 0.9, axis=0), 2),
    )


if __name__ == "__main__":
    trajs = planned(N)
    print("tasks", N, "trajectories", len(trajs))
    report()
