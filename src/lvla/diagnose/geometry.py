"""Boxes, ordered visits and time-free path distances (numpy only)."""

from __future__ import annotations

import numpy as np

from lvla.evaluate.metrics import visit_steps


def box_distance(points: np.ndarray, box: np.ndarray) -> np.ndarray:
    """Euclidean distance of points (..., 3) to the axis-aligned box (2, 3); 0 inside."""
    gap = np.maximum(box[0] - points, 0.0) + np.maximum(points - box[1], 0.0)
    return np.linalg.norm(gap, axis=-1)


def box_depth(points: np.ndarray, box: np.ndarray) -> np.ndarray:
    """L∞ depth of points (..., 3) inside the box: positive inside, negative outside."""
    return np.minimum(points - box[0], box[1] - points).min(axis=-1)


def visit_depths(positions: np.ndarray, targets: np.ndarray) -> list[float]:
    """The deepest L∞ depth reached inside each target visited in order (the eval needs only one sample inside:
    a shallow visit is a precision trap)."""
    steps = visit_steps(positions, targets)
    bounds = [*steps[1:], len(positions) - 1]
    spans = zip(steps, bounds, targets, strict=False)
    return [float(box_depth(positions[s : e + 1], box).max()) for s, e, box in spans]


def path_distance(points: np.ndarray, path: np.ndarray) -> np.ndarray:
    """(N,): distance of each point (N, 3) to the polyline ``path`` (M, 3), whatever the time."""
    if len(path) == 1:
        return np.linalg.norm(points - path[0], axis=-1)
    a, d = path[:-1], np.diff(path, axis=0)
    t = np.einsum("nmk,mk->nm", points[:, None] - a[None], d) / np.maximum((d * d).sum(-1), 1e-12)
    closest = a[None] + np.clip(t, 0.0, 1.0)[..., None] * d[None]
    return np.linalg.norm(points[:, None] - closest, axis=-1).min(axis=1)


def nearest_path_distance(points: np.ndarray, paths: list[np.ndarray]) -> np.ndarray:
    """(N,): distance of each point to the nearest of several polylines."""
    return np.min([path_distance(points, p) for p in paths], axis=0)
