"""Grid solvability check: can a point robot kept ``clearance`` from everything fly from S to every target?

Free space is the workspace shrunk by ``clearance`` minus every obstacle inflated by ``clearance``
(L-inf, i.e. box Minkowski sum). Touching an inflated obstacle counts as blocked (as in the CRATE
roadmap, :mod:`lvla.crate.roadmap`), so the certified path stays strictly more than ``clearance`` from
every obstacle; the workspace boundary itself counts as free (nodes lie on it). The grid has its nodes at
``workspace_lo + clearance + i * step`` per axis, so it spans exactly the shrunk workspace. Unlike a
plain cell-occupancy BFS, every edge is checked exactly:

* two neighbouring nodes (6-connectivity) are joined when the segment between them is free;
* a query point (S's centre, a target centre) is joined to those corners of its grid cell for which
  the axis-aligned box spanned by the point and the corner is free (so the joining segment is free).

A target is reachable when a BFS from the nodes joined to S's centre reaches a node joined to the
target's centre, so a reachable target has a certified collision-free polyline from S, independent of
how the grid happens to align with S. Runs in milliseconds for the default 10 x 8 x 3.2 m room.
"""

from __future__ import annotations

import itertools

import numpy as np

from lvla.scenes.model import Warehouse

EPS = 1e-9  # geometric tolerance of every clearance test, metres


def grid_axes(warehouse: Warehouse, clearance: float, step: float) -> list[np.ndarray]:
    """Node coordinates per axis (three 1-D arrays, metres); an axis is empty if the shrunk workspace is."""
    lo = np.asarray(warehouse.workspace_lo) + clearance
    hi = np.asarray(warehouse.workspace_hi) - clearance
    counts = [int(np.floor((hi[a] - lo[a]) / step + EPS)) + 1 if hi[a] >= lo[a] - EPS else 0 for a in range(3)]
    return [lo[a] + np.arange(counts[a]) * step for a in range(3)]


def _inflated(warehouse: Warehouse, clearance: float) -> np.ndarray:
    """Obstacles inflated by ``clearance`` + EPS (tested as open boxes: touching is blocked), shape (n, 2, 3)."""
    boxes = warehouse.obstacle_boxes.copy()
    boxes[:, 0] -= clearance + EPS
    boxes[:, 1] += clearance + EPS
    return boxes


def _outer(masks: list[np.ndarray]) -> np.ndarray:
    return masks[0][:, None, None] & masks[1][None, :, None] & masks[2][None, None, :]


def free_nodes(axes: list[np.ndarray], inflated: np.ndarray) -> np.ndarray:
    """Free grid nodes, boolean (nx, ny, nz): not in (or on) any inflated obstacle."""
    free = np.ones([len(a) for a in axes], dtype=bool)
    for lo, hi in inflated:
        free &= ~_outer([(ax > lo[a]) & (ax < hi[a]) for a, ax in enumerate(axes)])
    return free


def free_edges(axes: list[np.ndarray], inflated: np.ndarray, free: np.ndarray) -> list[np.ndarray]:
    """Per axis a, boolean arrays (shape of ``free`` less one along a): node k to k+1 along a is free."""
    edges = []
    for a in range(3):
        head, tail = [slice(None)] * 3, [slice(None)] * 3
        head[a], tail[a] = slice(None, -1), slice(1, None)
        ok = free[tuple(head)] & free[tuple(tail)]
        for lo, hi in inflated:
            masks = [(ax > lo[b]) & (ax < hi[b]) for b, ax in enumerate(axes)]
            masks[a] = (axes[a][:-1] < hi[a]) & (axes[a][1:] > lo[a])
            ok &= ~_outer(masks)
        edges.append(ok)
    return edges


def _box_free(lo: np.ndarray, hi: np.ndarray, inflated: np.ndarray) -> bool:
    return not np.any(np.all((lo < inflated[:, 1]) & (hi > inflated[:, 0]), axis=1))


def point_nodes(point: np.ndarray, warehouse: Warehouse, clearance: float, step: float) -> list[tuple[int, ...]]:
    """Grid nodes a point is joined to (see the module docstring); empty if the point itself is not free."""
    axes = grid_axes(warehouse, clearance, step)
    inflated = _inflated(warehouse, clearance)
    point = np.asarray(point, dtype=float)
    lo = np.asarray(warehouse.workspace_lo) + clearance - EPS
    hi = np.asarray(warehouse.workspace_hi) - clearance + EPS
    if any(len(ax) == 0 for ax in axes) or np.any(point < lo) or np.any(point > hi):
        return []
    if not _box_free(point, point, inflated):
        return []
    base = [int(np.clip(np.floor((point[a] - axes[a][0]) / step), 0, len(axes[a]) - 1)) for a in range(3)]
    corners = {
        tuple(min(b + d, len(axes[a]) - 1) for a, (b, d) in enumerate(zip(base, offs, strict=True)))
        for offs in itertools.product((0, 1), repeat=3)
    }
    joined = []
    for node in sorted(corners):
        xyz = np.array([axes[a][node[a]] for a in range(3)])
        if _box_free(np.minimum(point, xyz), np.maximum(point, xyz), inflated):
            joined.append(node)
    return joined


def reachable_nodes(warehouse: Warehouse, clearance: float, step: float) -> np.ndarray:
    """Boolean (nx, ny, nz): grid nodes a 6-connected BFS over free edges reaches from S's centre."""
    axes = grid_axes(warehouse, clearance, step)
    inflated = _inflated(warehouse, clearance)
    free = free_nodes(axes, inflated)
    edges = free_edges(axes, inflated, free)
    reached = np.zeros_like(free)
    for node in point_nodes(warehouse.start_centre, warehouse, clearance, step):
        reached[node] = True
    while True:  # breadth-first wavefront, one grid step per iteration
        grown = reached.copy()
        for a in range(3):
            head, tail = [slice(None)] * 3, [slice(None)] * 3
            head[a], tail[a] = slice(None, -1), slice(1, None)
            grown[tuple(tail)] |= reached[tuple(head)] & edges[a]
            grown[tuple(head)] |= reached[tuple(tail)] & edges[a]
        if np.array_equal(grown, reached):
            return reached
        reached = grown


def unreachable_targets(warehouse: Warehouse, clearance: float, step: float) -> list[int]:
    """Ids of targets whose centre the BFS from S's centre does not reach (all of them if S is not free)."""
    reached = reachable_nodes(warehouse, clearance, step)
    missing = []
    for target in warehouse.targets:
        nodes = point_nodes(target.centre, warehouse, clearance, step)
        if not any(reached[node] for node in nodes):
            missing.append(target.target_id)
    return missing
