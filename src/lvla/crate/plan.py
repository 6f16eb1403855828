"""CRATE on one problem instance: routes → corridors → timings → randomized Bézier QPs → trajectories.

Randomization touches only the objective (attractors α_q = clip_{B_q}(b_q + σ h_q ⊙ η)), the start
s_0 ~ U(S) and the time allocation (T ~ U[T_lo, T_hi], optional Dirichlet weights). With ``shared_starts``
(ours) the instance first draws that many starts and draw i flies from start i mod n: the rollouts of one start
share their whole first observation, so at τ = 0 only the formula can tell their chunks apart (branch
demonstrations branching at the start); the attractor draws are the same as without it. Draws are
grouped by (timing, route): every draw of a group reuses the group's QP factorization. Groups
run timing-major (all routes at the first timing, then the next timing, ...), and planning stops
once ``max_trajectories`` trajectories are kept, so the kept set spreads over every route.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, fields
from typing import Any

import numpy as np

from lvla.crate.bezier import evaluate
from lvla.crate.corridor import Corridor, CorridorError, build_corridor
from lvla.crate.model import Instance, Trajectory
from lvla.crate.qp import CorridorQP, QPConfig
from lvla.crate.roadmap import alternative_routes, build_roadmap
from lvla.crate.timing import allocate, duration_weights
from lvla.seeds import derive_seed


@dataclass(frozen=True)
class CrateConfig:
    """The frozen CRATE configuration (Appendix "Dataset"; the paper's values are in profiles/paper.yaml)."""

    margin: float  # m: roadmap clearance, > clearance so a corridor always fits
    clearance: float  # δ: corridor boxes keep this from obstacles and walls
    grid_step: float
    connect_radius: float  # r_c
    n_routes: int  # n_r
    route_penalty: float  # β
    growth_step: float
    max_box_extent: float
    timings_per_route: int
    draws_per_timing: int
    sigma: float  # σ
    duration_range: tuple[float, float]  # [T_lo, T_hi], s
    t_max: float
    dirichlet_kappa: float | None  # κ; None: w_q = ℓ_q
    rate_hz: float
    max_trajectories: int
    qp: QPConfig
    shared_starts: int | None = None  # ours: draws start from this many fixed s_0 per instance (None: each its own)
    inner_min_width: float = 0.2  # m: G̃_k scales the half-widths of axes wider than this (the paper: 0.2)
    inner_scale: float = 0.5  # G̃_k's half-widths on those axes, as a fraction of G_k's (the paper: 0.5)

    @classmethod
    def from_params(cls, crate: Any, rate_hz: float) -> CrateConfig:
        """From the ``crate`` params section and the sample rate (``max_trajectories_per_task`` per instance)."""
        names = [f.name for f in fields(cls) if f.name not in ("rate_hz", "max_trajectories", "qp", "duration_range")]
        return cls(
            **{n: getattr(crate, n) for n in names},
            duration_range=tuple(crate.duration_range),
            rate_hz=rate_hz,
            max_trajectories=crate.max_trajectories_per_task,
            qp=QPConfig.from_params(crate),
        )


def inner_box(target: np.ndarray, min_width: float = 0.2, scale: float = 0.5) -> np.ndarray:
    """G̃_k: concentric, half-widths times ``scale`` on axes wider than ``min_width`` (arrivals are visits, not
    grazes; the paper: halved above 0.2 m).

    Minimum snap puts an arrival on G̃_k's face nearest the route, so G̃_k sets how deep the demonstrations enter
    G_k. The paper's rule leaves an axis exactly 0.2 m wide whole: on the 0.2 m-thick start pad the arrival lands
    box_margin inside its face, and a policy 1 cm off misses it (``crate.inner_min_width``, ``crate.inner_scale``:
    ours)."""
    centre, half = target.mean(axis=0), (target[1] - target[0]) / 2
    half = np.where(2 * half > min_width, half * scale, half)
    return np.stack([centre - half, centre + half])


def inner_boxes(instance: Instance, spec: CrateConfig) -> np.ndarray:
    """(targets, 2, 3): every target's G̃_k under the spec's ``inner_min_width`` and ``inner_scale``."""
    return np.stack([inner_box(t, spec.inner_min_width, spec.inner_scale) for t in instance.targets])


def sample(control_points: np.ndarray, durations: np.ndarray, rate_hz: float) -> tuple[np.ndarray, ...]:
    """Time, position, velocity, acceleration at rate_hz from 0 to T (T is on the grid)."""
    steps = int(round(durations.sum() * rate_hz))
    time = np.arange(steps + 1) / rate_hz
    return time, *(evaluate(control_points, durations, time, order) for order in range(3))


def _attractors(boxes: np.ndarray, sigma: float, rng: np.random.Generator) -> np.ndarray:
    centre, half = boxes.mean(axis=1), (boxes[:, 1] - boxes[:, 0]) / 2
    return np.clip(centre + sigma * half * rng.standard_normal(centre.shape), boxes[:, 0], boxes[:, 1])


def _corridors(instance: Instance, spec: CrateConfig, counts: Counter) -> list[Corridor]:
    waypoints = np.concatenate([instance.start.mean(axis=0)[None], instance.targets.mean(axis=1)])
    roadmap = build_roadmap(
        instance.workspace, instance.obstacles, waypoints, spec.margin, spec.grid_step, spec.connect_radius
    )
    routes = alternative_routes(roadmap, spec.n_routes, spec.route_penalty)
    counts["routes_found"] += len(routes)
    corridors = []
    for route in routes:
        try:
            corridors.append(
                build_corridor(
                    route,
                    instance.start,
                    instance.workspace,
                    instance.obstacles,
                    spec.clearance,
                    spec.growth_step,
                    spec.max_box_extent,
                )
            )
        except CorridorError:
            counts["corridors_discarded"] += 1
    return corridors


def _shared_starts(instance: Instance, n: int | None, key: tuple) -> np.ndarray | None:
    """(n, 3) starts s_0 ~ U(S) shared by the instance's draws, or None."""
    if n is None:
        return None
    rng = np.random.default_rng(derive_seed(*key, "shared_starts"))
    return rng.uniform(instance.start[0], instance.start[1], size=(n, 3))


def plan_instance(instance: Instance, spec: CrateConfig, seed: int) -> tuple[list[Trajectory], dict[str, int]]:
    """Up to ``spec.max_trajectories`` admissible trajectories and the per-step counts."""
    counts: Counter = Counter(routes_found=0, corridors_discarded=0, qp_draws=0, qp_infeasible=0, qp_inaccurate=0)
    corridors = _corridors(instance, spec, counts)
    inner = inner_boxes(instance, spec)
    kept: list[Trajectory] = []
    key = (seed, "crate", instance.env_id, instance.task_id)
    shared = _shared_starts(instance, spec.shared_starts, key)
    for timing in range(spec.timings_per_route):
        for route, corridor in enumerate(corridors):
            if len(kept) >= spec.max_trajectories:
                break
            t_rng = np.random.default_rng(derive_seed(*key, route, "timing", timing))
            total = t_rng.uniform(*spec.duration_range)
            weights = duration_weights(corridor.lengths, t_rng, spec.dirichlet_kappa)
            durations = allocate(weights, corridor.leg_ends, total, spec.rate_hz, spec.t_max)
            reach = dict(zip(corridor.leg_ends, inner, strict=True))
            qp = CorridorQP(corridor.boxes, reach, durations, spec.qp)
            for draw in range(spec.draws_per_timing):
                if len(kept) >= spec.max_trajectories:
                    break
                draw_id = timing * spec.draws_per_timing + draw
                draw_seed = derive_seed(*key, route, draw_id)
                rng = np.random.default_rng(draw_seed)
                start = rng.uniform(instance.start[0], instance.start[1])
                if shared is not None:  # drawn all the same, so the attractors below match the unshared draw's
                    start = shared[draw_id % len(shared)]
                ctrl, status = qp.solve(start, _attractors(corridor.boxes, spec.sigma, rng))
                counts["qp_draws"] += 1
                if ctrl is None:
                    counts[f"qp_{status}"] += 1
                    continue
                knots = np.cumsum(durations)[list(corridor.leg_ends)]
                target_times = np.round(knots * spec.rate_hz) / spec.rate_hz
                kept.append(
                    Trajectory(
                        instance.env_id,
                        instance.task_id,
                        route,
                        timing,
                        draw_id,
                        draw_seed,
                        durations,
                        ctrl,
                        target_times,
                        *sample(ctrl, durations, spec.rate_hz),
                    )
                )
    counts["trajectories_kept"] = len(kept)
    return kept, dict(counts)
