"""Premise of φ-targeted branches (issue 32's next lever): from a parent's rendered step, plan a branch whose
corridor boxes are tightened by one predicate of a training formula G_[a,b](π) or F_[a,b](π) that the parent
violates (π on one axis: its bound on every segment overlapping [a, b] for G, on the segment overlapping it most
for F); report how often the branch is feasible, how often it then satisfies φ, and how fast it leaves its parent.
Runs on the eighth patch's worktree (/tmp/s45), the first N tasks, one worker; `tgt_crate.py` writes the same
branches as crate and monitor tables."""
import re, sys
from collections import Counter
import numpy as np
from lvla import config
from lvla.crate import plan as P
from lvla.crate import branch as B
from lvla.crate.bezier import evaluate
from lvla.crate.generate import generate, instance_for
from lvla.crate.qp import CorridorQP
from lvla.crate.timing import allocate
from lvla.scenes.tables import read_scenes
from lvla.sim.episode import held
from lvla.stl.robustness import robustness
import pyarrow.parquet as pq
from pathlib import Path
from types import SimpleNamespace
A = Path("/tmp/s45/artifacts"); N = int(sys.argv[1]) if len(sys.argv) > 1 else 6
params = config.load("/tmp/params.s45.orig.yaml", "/work/main/reports/sweeps/formula_levers/eighth/overlays/br2.yaml")
bank = pq.read_table(A / "formulas/bank.parquet").to_pandas()
rx = re.compile(r"^(always|eventually)\[(\d+):(\d+)\]\(([xyz]) ([<>]=) ([-0-9.]+)\)$")
simple = [(t, rx.match(t).groups()) for t in bank[bank.split == "train"].text if rx.match(t)]
AX = {"x": 0, "y": 1, "z": 2}
TRIES = int(sys.argv[2]) if len(sys.argv) > 2 else 20
counts, rows = Counter(), []  # status of every branch draw; (ρ, separation at 1-4 s, operator) of each planned

def corridor(problem, spec, sigma, rate_hz, t_max, rng, k):
    """What a branch from step k plans through (the remaining boxes, timing, attractor noise, the start's motion,
    segment times), drawn from ``rng`` in the order the ninth sitting's runs drew them; None if the timing fails.
    Shared with the tenth sitting's `targeted_any.py`."""
    parent = problem.parent; t_b = parent.time[k]
    q, u, head, rest, ends = B._remaining(problem, t_b)
    scale = rng.uniform(*spec.time_scale)
    try: durations = allocate(rest, ends, rest.sum() * scale, rate_hz, t_max - t_b)
    except ValueError: return None
    jerk = evaluate(parent.control_points, parent.durations, np.array([t_b]), order=3)[0]
    return SimpleNamespace(
        q=q, u=u, head=head, ends=ends, durations=durations,
        reach={end: problem.inner[len(problem.inner) - len(ends) + i] for i, end in enumerate(ends)},
        sigma=sigma if spec.sigma is None else spec.sigma,
        noise=rng.standard_normal((len(problem.boxes) - q, 3)),
        motion=np.stack([parent.velocity[k], parent.acceleration[k], jerk]),
        s0=t_b + np.concatenate([[0.0], np.cumsum(durations)[:-1]]), s1=t_b + np.cumsum(durations))


def solve(cor, boxes, qp, parent, k):
    """The moving-start QP through the tightened ``boxes`` (attractors drawn inside them): (ctrl, status)."""
    att = np.clip(boxes.mean(axis=1) + cor.sigma * (boxes[:, 1] - boxes[:, 0]) / 2 * cor.noise, boxes[:, 0], boxes[:, 1])
    return CorridorQP(boxes, cor.reach, cor.durations, qp, moving_start=True).solve(parent.position[k], att, cor.motion)


def spliced(cor, ctrl, parent, k, formula, ep, rate_hz, seed, branch):
    """The branch, its ρ of ``formula`` and its distance from the parent 1-4 s after the branch point."""
    br = B._spliced(parent, k, cor.q, cor.u, cor.head, ctrl, cor.durations, cor.ends, rate_hz, seed, branch)
    flown = held(br.position, 301)
    r = float(robustness([formula], flown[None])[0, 0])
    return br, r, [float(np.linalg.norm(flown[k + 10 * j] - ep[k + 10 * j])) for j in (1, 2, 3, 4)]


def targeted(problem, spec, qp, sigma, rate_hz, t_max, seed, branch):
    parent, rng = problem.parent, np.random.default_rng(seed)
    steps = B.branch_steps(parent, spec.every)
    if len(steps) == 0: return None, "none"
    k = int(rng.choice(steps)); t_b = parent.time[k]
    ep = held(parent.position, 301)
    rho = robustness([t for t, _ in simple], ep[None])[0]
    cand = [i for i, (t, g) in enumerate(simple) if rho[i] <= -0.05 and int(g[1]) / rate_hz >= t_b + 1.0]
    if not cand: counts["no_formula"] += 1; return None, "none"
    cor = corridor(problem, spec, sigma, rate_hz, t_max, rng, k)
    if cor is None: return None, "timing"
    q, s0, s1 = cor.q, cor.s0, cor.s1
    last = "none"
    for i in rng.permutation(cand)[:TRIES]:
        text, (op_t, a, b, sig, op, c) = simple[int(i)]
        boxes = problem.boxes[q:].copy()
        lo_w, hi_w = int(a) / rate_hz, int(b) / rate_hz
        overlap = np.minimum(s1, hi_w) - np.maximum(s0, lo_w)
        segs = np.flatnonzero(overlap > 0) if op_t == "always" else ([int(np.argmax(overlap))] if overlap.max() > 0 else [])
        if len(segs) == 0: last = "window_past_end"; continue
        ax, cc = AX[sig], float(c)
        for sg in segs:
            if op == "<=": boxes[sg, 1, ax] = min(boxes[sg, 1, ax], cc - 0.05)
            else: boxes[sg, 0, ax] = max(boxes[sg, 0, ax], cc + 0.05)
        if (boxes[:, 0] > boxes[:, 1]).any(): last = "box_empty"; continue
        try: ctrl, status = solve(cor, boxes, qp, parent, k)
        except ValueError: last = "target_misses_box"; continue
        if ctrl is None: last = status; continue
        break
    else:
        return None, last
    br, r, d = spliced(cor, ctrl, parent, k, text, ep, rate_hz, seed, branch)
    rows.append((r, d, op_t))
    return br, "solved"

def recorded(*a, **k):
    out = targeted(*a, **k); counts['status_' + out[1]] += 1; return out


def planned(n):
    """Every CRATE trajectory of the first ``n`` tasks, with targeted branches in place of the random ones."""
    P.plan_branch = recorded
    scenes = read_scenes(A / "scenes/envs.parquet", A / "scenes/tasks.parquet")
    insts = [instance_for(scenes.warehouses[t.env_id], t) for t in list(scenes.tasks.values())[:n]]
    trajs, _ = generate(insts, P.CrateConfig.from_params(params.crate, params.rate_hz), params.seed, runner="threads", workers=1)
    return trajs


if __name__ == "__main__":
    trajs = planned(N)
    print("tasks", N, "trajectories", len(trajs), "branches planned", len(rows), dict(counts))
    if rows:
        r = np.array([x[0] for x in rows]); d = np.array([x[1] for x in rows])
        print(f"branch satisfies φ (ρ >= 0.05): {100*(r >= 0.05).mean():.1f} %, ρ >= 0: {100*(r >= 0).mean():.1f} % of {len(r)}")
        for kind in ("always", "eventually"):
            m = np.array([x[2] == kind for x in rows])
            if m.any(): print(f"  {kind}: {m.sum()} branches, satisfy {100*(r[m] >= 0.05).mean():.1f} %")
        print("separation from parent, median at 1/2/3/4 s:", np.round(np.median(d, axis=0), 2), "q90", np.round(np.quantile(d, 0.9, axis=0), 2))
