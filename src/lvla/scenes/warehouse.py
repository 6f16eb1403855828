"""Seeded randomized warehouses of axis-aligned boxes, and their grid solvability check.

A draw places, in this order (all lengths metres):

* the start region S (half-widths ``spec.start_half``) near a random floor corner, its bottom at
  ``z = clearance`` and its sides at least ``clearance`` from the two nearest walls;
* shelves against a random wall (0-0.1 m from it), 0.5-0.8 deep, 1.5-3 long, 1.6-2.4 high; the height
  is capped at ``H - 2 clearance - 2 target_half[z]`` (2.06 m by default) so that a target box fits
  above every shelf;
* tables, pallets and crates anywhere at least ``min_gap`` from the walls. A table is modelled as one
  solid box from the floor to its 0.7-0.8 m top (legs and the space under it are not free space);
  footprints 1.0-1.6 x 0.6-0.9. Pallets are 1.0-1.2 x 0.8-1.0 x 0.15-0.3, crates cubes of 0.4-0.8.

Any two obstacle footprints are at least ``min_gap`` apart (L-inf), and at least ``min_gap`` from S's
footprint. Each obstacle gets a colour not used by another obstacle of its kind, so "the red crate" is
unique. Targets (see :func:`_place_targets`) follow; the draw is kept only if ``spec.n_targets[0]``
targets fit and :func:`lvla.scenes.solvability.unreachable_targets` is empty, otherwise the layout is
redrawn from the same Generator (up to ``spec.max_resamples`` times), so the result is deterministic
given the rng state.
"""

from __future__ import annotations

from collections import Counter

import numpy as np

from lvla.scenes.model import START_PAD_NAME, Obstacle, SceneConfig, Target, Vec3, Warehouse, vec3
from lvla.scenes.solvability import EPS, unreachable_targets

PALETTE: dict[str, tuple[float, float, float, float]] = {
    "red": (0.85, 0.10, 0.10, 1.0),
    "blue": (0.10, 0.25, 0.90, 1.0),
    "green": (0.10, 0.65, 0.20, 1.0),
    "yellow": (0.95, 0.85, 0.10, 1.0),
    "orange": (1.00, 0.50, 0.00, 1.0),
    "purple": (0.55, 0.20, 0.75, 1.0),
    "white": (0.95, 0.95, 0.95, 1.0),
    "black": (0.08, 0.08, 0.08, 1.0),
    "cyan": (0.00, 0.80, 0.85, 1.0),
    "brown": (0.50, 0.30, 0.12, 1.0),
    "pink": (1.00, 0.45, 0.70, 1.0),
}
KINDS = ("shelf", "table", "pallet", "crate")  # placement order: big assets first
PLACEMENT_TRIES = 200  # random positions tried per obstacle before the draw is abandoned
FRONT_HEIGHT = (0.5, 1.5)  # centre height range of targets beside crates and pallets, metres


def box_gap(a_lo: np.ndarray, a_hi: np.ndarray, b_lo: np.ndarray, b_hi: np.ndarray) -> float:
    """L-inf distance between two boxes of any dimension (negative: depth of overlap), metres."""
    return float(np.max(np.maximum(np.asarray(b_lo) - a_hi, np.asarray(a_lo) - b_hi)))


def _mm(values: np.ndarray) -> Vec3:
    return vec3(np.round(values, 3))


def _place_start(spec: SceneConfig, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """S near a random corner, 0-0.5 m further from the two walls than ``clearance``; bottom at ``clearance``."""
    size, width, c = np.asarray(spec.workspace), 2 * np.asarray(spec.start_half), spec.clearance
    jitter = np.round(rng.uniform(0.0, 0.5, size=2), 3)
    corner = rng.integers(0, 2, size=2)
    lo_xy = np.where(corner == 0, c + jitter, size[:2] - c - jitter - width[:2])
    lo = np.array([lo_xy[0], lo_xy[1], c])
    return lo, lo + width


def _shelf_footprint(spec: SceneConfig, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """A shelf against a random wall: (lo, hi) of its footprint in the xy plane."""
    size = np.asarray(spec.workspace[:2])
    wall = int(rng.integers(0, 4))  # 0: x=0, 1: x=W, 2: y=0, 3: y=D
    across, along = (0, 1) if wall < 2 else (1, 0)
    depth, length = rng.uniform(0.5, 0.8), min(rng.uniform(1.5, 3.0), size[along])
    offset = rng.uniform(0.0, 0.1)
    lo = np.zeros(2)
    lo[along] = rng.uniform(0.0, size[along] - length)
    lo[across] = offset if wall % 2 == 0 else size[across] - offset - depth
    hi = lo.copy()
    hi[along] += length
    hi[across] += depth
    return lo, hi


def _asset_size(kind: str, spec: SceneConfig, rng: np.random.Generator) -> tuple[np.ndarray, float]:
    """Footprint (2,) and height of a free-standing asset, metres (footprint randomly rotated by 90 deg)."""
    if kind == "crate":
        edge = rng.uniform(0.4, 0.8)
        return np.array([edge, edge]), edge
    if kind == "pallet":
        footprint, height = np.array([rng.uniform(1.0, 1.2), rng.uniform(0.8, 1.0)]), rng.uniform(0.15, 0.3)
    else:  # table: one solid box up to its top
        footprint, height = np.array([rng.uniform(1.0, 1.6), rng.uniform(0.6, 0.9)]), rng.uniform(0.7, 0.8)
    return (footprint[::-1] if rng.integers(0, 2) else footprint), height


def _shelf_height(spec: SceneConfig, rng: np.random.Generator) -> float:
    """1.6-2.4 m, capped (1 mm below, for rounding) so that a target box fits above the shelf."""
    cap = spec.workspace[2] - 2 * spec.clearance - 2 * spec.target_half[2] - 0.001
    return rng.uniform(1.6, min(2.4, cap) if cap > 1.6 else 2.4)


def _place_obstacle(
    kind: str, spec: SceneConfig, rng: np.random.Generator, taken: list[tuple[np.ndarray, np.ndarray]]
) -> tuple[np.ndarray, np.ndarray] | None:
    """A 3-D box for one asset, ``min_gap`` clear of every footprint in ``taken``; None if none found."""
    size = np.asarray(spec.workspace[:2])
    for _ in range(PLACEMENT_TRIES):
        if kind == "shelf":
            lo, hi = _shelf_footprint(spec, rng)
            height = _shelf_height(spec, rng)
        else:
            footprint, height = _asset_size(kind, spec, rng)
            room = size - 2 * spec.min_gap - footprint
            if np.any(room < 0):
                return None
            lo = spec.min_gap + rng.uniform(0.0, 1.0, size=2) * room
            hi = lo + footprint
        lo, hi = np.asarray(_mm(np.append(lo, 0.0))), np.asarray(_mm(np.append(hi, height)))
        if all(box_gap(lo[:2], hi[:2], t_lo, t_hi) >= spec.min_gap - EPS for t_lo, t_hi in taken):
            return lo, hi
    return None


def _place_obstacles(
    spec: SceneConfig, rng: np.random.Generator, start: tuple[np.ndarray, np.ndarray]
) -> list[Obstacle] | str:
    """All obstacles of a draw, or the reason (str) the layout did not fit."""
    pad = max(0.0, spec.clearance - spec.min_gap)  # S keeps max(min_gap, clearance) from every footprint
    taken = [(start[0][:2] - pad, start[1][:2] + pad)]
    obstacles: list[Obstacle] = []
    for kind in KINDS:
        low, high = getattr(spec, "n_shelves" if kind == "shelf" else f"n_{kind}s")
        count = int(rng.integers(low, high + 1))
        if count > len(PALETTE):
            raise ValueError(f"SceneConfig.n_{kind}s: at most {len(PALETTE)} per kind (palette size)")
        colours = rng.permutation(list(PALETTE))[:count]
        for colour in colours:
            box = _place_obstacle(kind, spec, rng, taken)
            if box is None:
                return f"no room for obstacle {len(obstacles) + 1}, a {kind}"
            taken.append((box[0][:2], box[1][:2]))
            obstacles.append(
                Obstacle(f"{colour} {kind}", kind, str(colour), PALETTE[colour], vec3(box[0]), vec3(box[1]))
            )
    return obstacles


def _target_fits(lo: np.ndarray, hi: np.ndarray, spec: SceneConfig, boxes: np.ndarray) -> bool:
    """Inside the workspace shrunk by ``clearance`` and ``clearance`` (L-inf) from every obstacle box."""
    c = spec.clearance
    if np.any(lo < c - EPS) or np.any(hi > np.asarray(spec.workspace) - c + EPS):
        return False
    return all(box_gap(lo, hi, b[0], b[1]) >= c - EPS for b in boxes)


def _candidate(
    obstacle: Obstacle, spec: SceneConfig, rng: np.random.Generator, boxes: np.ndarray
) -> tuple[np.ndarray, np.ndarray, str] | None:
    """A target box (lo, hi, name) at one obstacle, or None if none fits."""
    half, c = np.asarray(spec.target_half), spec.clearance
    o_lo, o_hi = np.asarray(obstacle.lo), np.asarray(obstacle.hi)
    clamp_lo, clamp_hi = c + half, np.asarray(spec.workspace) - c - half
    if obstacle.kind in ("shelf", "table"):
        centre = (o_lo + o_hi) / 2
        centre[2] = o_hi[2] + c + half[2]
        centre[:2] = np.clip(centre[:2], clamp_lo[:2], clamp_hi[:2])
        options = [(centre, "the top of" if obstacle.kind == "shelf" else "the space above")]
    else:  # beside it, on the side facing the room centre first
        to_room = np.asarray(spec.workspace[:2]) / 2 - (o_lo[:2] + o_hi[:2]) / 2
        sides = sorted(((a, s) for a in (0, 1) for s in (1, -1)), key=lambda a_s: -a_s[1] * to_room[a_s[0]])
        z = float(np.clip(rng.uniform(*FRONT_HEIGHT), clamp_lo[2], clamp_hi[2]))
        options = []
        for axis, sign in sides:
            centre = np.append(np.clip((o_lo[:2] + o_hi[:2]) / 2, clamp_lo[:2], clamp_hi[:2]), z)
            centre[axis] = o_hi[axis] + c + half[axis] if sign > 0 else o_lo[axis] - c - half[axis]
            options.append((centre, "the front of"))
    for centre, prefix in options:
        lo = np.asarray(_mm(centre - half))
        hi = np.round(lo + 2 * half, 9)  # exact size (to 1 nm), corners on a mm grid
        if _target_fits(lo, hi, spec, boxes):
            return lo, hi, f"{prefix} the {obstacle.name}"
    return None


def _place_targets(
    obstacles: list[Obstacle], spec: SceneConfig, rng: np.random.Generator, start: tuple[np.ndarray, np.ndarray]
) -> list[Target]:
    """The start pad (id 0), then at most one target per obstacle, kinds interleaved round-robin.

    Shelves get "the top of the X shelf" and tables "the space above the X table": a box centred over
    the asset (pulled inside the shrunk workspace), its bottom ``clearance`` above the top. Crates and
    pallets get "the front of the X crate": a box beside the side facing the room centre (or the next
    side that fits), ``clearance`` from it, centre height drawn in 0.5-1.5 m. A candidate is kept when
    it fits (:func:`_target_fits`) and its centre is ``min_target_separation`` from all kept ones.
    """
    boxes = np.asarray([(o.lo, o.hi) for o in obstacles], dtype=float).reshape(-1, 2, 3)
    targets = [Target(0, START_PAD_NAME, -1, vec3(start[0]), vec3(start[1]))]
    centres = [(start[0] + start[1]) / 2]
    by_kind = {kind: [int(i) for i in rng.permutation(len(obstacles)) if obstacles[i].kind == kind] for kind in KINDS}
    kinds = [KINDS[int(k)] for k in rng.permutation(len(KINDS))]
    order = [by_kind[k][r] for r in range(len(obstacles)) for k in kinds if r < len(by_kind[k])]
    for index in order:
        if len(targets) >= spec.n_targets[1]:
            break
        found = _candidate(obstacles[index], spec, rng, boxes)
        if found is None:
            continue
        lo, hi, name = found
        centre = (lo + hi) / 2
        if all(np.linalg.norm(centre - other) >= spec.min_target_separation for other in centres):
            targets.append(Target(len(targets), name, index, vec3(lo), vec3(hi)))
            centres.append(centre)
    return targets


_RELAX = {
    "layout": "fewer obstacles (n_shelves, n_crates, n_pallets, n_tables), a smaller min_gap or a larger workspace",
    "targets": "a lower n_targets low end, smaller clearance, target_half or min_target_separation, "
    "or a larger workspace",
    "unreachable": "a smaller clearance or grid_step, a larger min_gap, or fewer obstacles",
}


def _check_spec_fits(spec: SceneConfig) -> None:
    size, c = np.asarray(spec.workspace), spec.clearance
    for what, half in (("start_half", spec.start_half), ("target_half", spec.target_half)):
        if np.any(2 * np.asarray(half) > size - 2 * c):
            raise ValueError(
                f"SceneConfig: a box of half-widths {what}={half} does not fit in the workspace {spec.workspace} "
                f"shrunk by clearance={c}; relax clearance or {what}, or enlarge workspace"
            )


def generate_warehouse(env_id: int, spec: SceneConfig, rng: np.random.Generator) -> Warehouse:
    """A solvable random warehouse (see the module docstring); ValueError after ``max_resamples`` failed draws."""
    _check_spec_fits(spec)
    failures: Counter[str] = Counter()
    last: dict[str, str] = {}
    for _ in range(spec.max_resamples):
        start = _place_start(spec, rng)
        obstacles = _place_obstacles(spec, rng, start)
        if isinstance(obstacles, str):
            failures["layout"] += 1
            last["layout"] = obstacles
            continue
        targets = _place_targets(obstacles, spec, rng, start)
        if len(targets) < spec.n_targets[0]:
            failures["targets"] += 1
            last["targets"] = f"only {len(targets)} of the required {spec.n_targets[0]} targets fit"
            continue
        lo, hi = vec3((0, 0, 0)), vec3(spec.workspace)
        warehouse = Warehouse(env_id, lo, hi, tuple(obstacles), vec3(start[0]), vec3(start[1]), tuple(targets))
        missing = unreachable_targets(warehouse, spec.clearance, spec.grid_step)
        if not missing:
            return warehouse
        failures["unreachable"] += 1
        last["unreachable"] = "targets unreachable from S: " + ", ".join(targets[i].name for i in missing)
    details = "; ".join(f"{n} x {kind} ({last[kind]}): try {_RELAX[kind]}" for kind, n in failures.most_common())
    raise ValueError(
        f"generate_warehouse(env_id={env_id}): no valid warehouse in max_resamples={spec.max_resamples} draws. "
        f"{details}"
    )


__all__ = ["KINDS", "PALETTE", "box_gap", "generate_warehouse"]
