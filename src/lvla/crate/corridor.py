"""Safe flight corridors: boxes grown face by face from a route, δ-clear of every obstacle.

B_1 is grown from the start region S (so S ⊆ B_1); then every route segment seeds a box (its
bounding box, split in halves while that box is not δ-clear) and each box is grown face by face,
``growth_step`` per face per round, as far as the obstacles inflated by δ and the walls allow, up
to ``max_extent`` per axis. The walls are the workspace shrunk by δ as well: the drone keeps the
same clearance from a wall as from a shelf. A corridor satisfies
(C1) no box meets an obstacle, (C2) consecutive boxes overlap, (C3) the route lies in the boxes,
and S ⊆ B_1; a route for which any check fails is discarded, never emitted.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from lvla.crate.geometry import box_contains, boxes_intersect, boxes_overlap_interior, inflate, shrink
from lvla.crate.roadmap import Route

MAX_SPLIT_DEPTH = 8


@dataclass(frozen=True)
class Corridor:
    """Boxes (M, 2, 3); ``leg_ends[k]``: the box at whose end the trajectory must be inside target k."""

    boxes: np.ndarray
    leg_ends: tuple[int, ...]
    lengths: np.ndarray  # the default duration weights w_q (path length per box, see _duration_weights)


class CorridorError(ValueError):
    """A route for which no corridor satisfying (C1)-(C3) was found."""


def _max_extension(box: np.ndarray, axis: int, side: int, walls: np.ndarray, blocked: np.ndarray) -> float:
    """How far face (axis, side) of ``box`` can move outward before touching an inflated obstacle or a wall."""
    others = [a for a in range(3) if a != axis]
    lo, hi = box[0], box[1]
    across = np.ones(len(blocked), dtype=bool)
    for a in others:  # obstacles whose cross-section overlaps the face (strictly: touching is fine)
        across &= (blocked[:, 0, a] < hi[a]) & (blocked[:, 1, a] > lo[a])
    if side > 0:
        ahead = across & (blocked[:, 0, axis] >= hi[axis])
        limit = min(walls[1, axis], blocked[ahead, 0, axis].min(initial=np.inf))
        return max(0.0, limit - hi[axis])
    ahead = across & (blocked[:, 1, axis] <= lo[axis])
    limit = max(walls[0, axis], blocked[ahead, 1, axis].max(initial=-np.inf))
    return max(0.0, lo[axis] - limit)


def grow_box(seed: np.ndarray, walls: np.ndarray, blocked: np.ndarray, step: float, max_extent: float) -> np.ndarray:
    """Grow ``seed`` face by face in rounds of at most ``step`` per face until nothing can grow."""
    box = np.array(seed, dtype=float, copy=True)
    grew = True
    while grew:
        grew = False
        for axis in range(3):
            for side in (1, -1):
                room = max_extent - (box[1, axis] - box[0, axis])
                amount = min(step, room, _max_extension(box, axis, side, walls, blocked))
                if amount > 1e-9:
                    box[1 if side > 0 else 0, axis] += side * amount
                    grew = True
    return box


def _is_clear(box: np.ndarray, walls: np.ndarray, blocked: np.ndarray) -> bool:
    return box_contains(walls, box) and not boxes_overlap_interior(box, blocked).any()


def _seeds(a: np.ndarray, b: np.ndarray, walls: np.ndarray, blocked: np.ndarray, depth: int = 0) -> list[np.ndarray]:
    """Bounding boxes of pieces of segment ab, halved until each piece's box is clear."""
    box = np.stack([np.minimum(a, b), np.maximum(a, b)])
    if _is_clear(box, walls, blocked):
        return [box]
    if depth >= MAX_SPLIT_DEPTH:
        raise CorridorError(f"segment {a.round(3)} -> {b.round(3)} has no clear seed box")
    mid = (a + b) / 2
    return _seeds(a, mid, walls, blocked, depth + 1) + _seeds(mid, b, walls, blocked, depth + 1)


def build_corridor(
    route: Route,
    start_region: np.ndarray,
    workspace: np.ndarray,
    obstacles: np.ndarray,
    clearance: float,
    growth_step: float,
    max_extent: float,
) -> Corridor:
    """The safe flight corridor of ``route``; raises :class:`CorridorError` if (C1)-(C3) cannot hold."""
    walls, blocked = shrink(workspace, clearance), inflate(obstacles, clearance)
    if not _is_clear(start_region, walls, blocked):
        raise CorridorError("the start region is not clear of the obstacles by the corridor clearance")
    boxes = [grow_box(start_region, walls, blocked, growth_step, max_extent)]
    lengths = [0.0]  # B_1: set by _duration_weights
    leg_ends, points = [], route.points
    for i in range(len(points) - 1):
        for seed in _seeds(points[i], points[i + 1], walls, blocked):
            boxes.append(grow_box(seed, walls, blocked, growth_step, max_extent))
            lengths.append(float(np.linalg.norm(seed[1] - seed[0])))
        if i + 1 in route.leg_ends:
            leg_ends.append(len(boxes) - 1)
    corridor = Corridor(np.stack(boxes), tuple(leg_ends), _duration_weights(np.array(lengths)))
    check_corridor(corridor, route, start_region, obstacles)
    return corridor


def _duration_weights(lengths: np.ndarray) -> np.ndarray:
    """w_q: the path length through each box, B_1 given the median length, every weight floored at half the median.

    B_1 holds no route segment (it is grown from S), and halving a segment to find clear seed boxes
    makes short pieces; durations in proportion to such tiny lengths would make Δ_q^{-7} explode and
    leave no time to accelerate. The floor keeps every box's time within a factor 2 of a typical one.
    """
    lengths = lengths.copy()
    typical = float(np.median(lengths[1:])) if len(lengths) > 1 else 1.0
    lengths[0] = typical
    return np.maximum(lengths, 0.5 * typical)


def check_corridor(corridor: Corridor, route: Route, start_region: np.ndarray, obstacles: np.ndarray) -> None:
    """(C1) boxes miss the obstacles, (C2) consecutive boxes meet, (C3) the route is covered, S ⊆ B_1."""
    boxes = corridor.boxes
    if any(boxes_overlap_interior(b, obstacles).any() for b in boxes):
        raise CorridorError("(C1) a corridor box meets an obstacle")
    if not all(boxes_intersect(boxes[q], boxes[q + 1]) for q in range(len(boxes) - 1)):
        raise CorridorError("(C2) two consecutive corridor boxes do not overlap")
    if not box_contains(boxes[0], start_region):
        raise CorridorError("the start region is not inside the first corridor box")
    samples = np.concatenate([np.linspace(a, b, 17) for a, b in zip(route.points[:-1], route.points[1:], strict=True)])
    inside = (samples[:, None, :] >= boxes[None, :, 0] - 1e-9) & (samples[:, None, :] <= boxes[None, :, 1] + 1e-9)
    if not inside.all(axis=-1).any(axis=1).all():
        raise CorridorError("(C3) part of the route lies outside the corridor")
