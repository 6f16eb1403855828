"""Axis-aligned boxes as (…, 2, 3) arrays [[lo], [hi]], and segment-box intersection."""

from __future__ import annotations

import numpy as np


def inflate(boxes: np.ndarray, margin: float) -> np.ndarray:
    """O ⊕ [-m, m]^3 for every box (boxes: (n, 2, 3))."""
    out = np.array(boxes, dtype=float, copy=True)
    out[..., 0, :] -= margin
    out[..., 1, :] += margin
    return out


def shrink(box: np.ndarray, margin: float) -> np.ndarray:
    """A box (2, 3) shrunk by ``margin`` on every face."""
    return inflate(box, -margin)


def points_in_boxes(points: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """(P, B) bool: point p lies in the closed box b."""
    p = points[:, None, :]
    return ((p >= boxes[None, :, 0, :]) & (p <= boxes[None, :, 1, :])).all(axis=-1)


def segments_hit_boxes(starts: np.ndarray, ends: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """(E,) bool: segment e touches any closed box (slab test), segments (E, 3) -> (E, 3).

    Touching counts as a hit, so a segment reported free keeps a positive distance from every box.
    """
    if len(boxes) == 0 or len(starts) == 0:
        return np.zeros(len(starts), dtype=bool)
    p = starts[:, None, :]  # (E, 1, 3)
    direction = (ends - starts)[:, None, :]
    lo, hi = boxes[None, :, 0, :], boxes[None, :, 1, :]  # (1, B, 3)
    parallel = np.abs(direction) < 1e-12
    with np.errstate(divide="ignore", invalid="ignore"):
        t1 = (lo - p) / direction
        t2 = (hi - p) / direction
    t_near = np.where(parallel, -np.inf, np.minimum(t1, t2))
    t_far = np.where(parallel, np.inf, np.maximum(t1, t2))
    outside_slab = parallel & ((p < lo) | (p > hi))
    enter = t_near.max(axis=-1)
    leave = t_far.min(axis=-1)
    hit = (enter <= leave) & (leave >= 0.0) & (enter <= 1.0) & ~outside_slab.any(axis=-1)
    return hit.any(axis=1)


def boxes_overlap_interior(box: np.ndarray, boxes: np.ndarray) -> np.ndarray:
    """(B,) bool: ``box`` (2, 3) and each of ``boxes`` share interior points (touching faces do not count)."""
    if len(boxes) == 0:
        return np.zeros(0, dtype=bool)
    return ((box[0] < boxes[:, 1, :]) & (box[1] > boxes[:, 0, :])).all(axis=-1)


def box_contains(outer: np.ndarray, inner: np.ndarray, tol: float = 0.0) -> bool:
    """``inner`` (2, 3) lies in ``outer`` (2, 3), up to ``tol``."""
    return bool((inner[0] >= outer[0] - tol).all() and (inner[1] <= outer[1] + tol).all())


def boxes_intersect(a: np.ndarray, b: np.ndarray) -> bool:
    """Closed boxes a and b share at least one point."""
    return bool((a[0] <= b[1]).all() and (b[0] <= a[1]).all())
