"""CRATE's roadmap R = (V, E, ℓ) and the penalized alternative routes through the targets.

V: the start-region centre, the target centres, and a workspace grid clear of the obstacles
inflated by the margin m (and at least m from the walls). E: pairs within r_c whose segment
misses every inflated obstacle, weighted by length. A route is a shortest polyline through
the targets in order; after each route its edges' weights are multiplied by β so the next
query prefers another way round (Yen / Bhattacharya-style diversity). Routes are simplified
by line-of-sight shortcuts inside each leg (still clear of the inflated obstacles), which keeps
corridors to a few boxes; routes that become identical are kept once.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from lvla.crate.geometry import inflate, points_in_boxes, segments_hit_boxes, shrink


@dataclass(frozen=True)
class Roadmap:
    """Vertices (V, 3); undirected edges (E, 2) with lengths (E,); waypoint vertex ids (start, targets...)."""

    points: np.ndarray
    edges: np.ndarray
    lengths: np.ndarray
    waypoints: tuple[int, ...]
    blocked: np.ndarray  # the obstacles inflated by the margin, (B, 2, 3)


@dataclass(frozen=True)
class Route:
    """A polyline (n, 3) from the start through the targets; ``leg_ends[k]`` is the index of target k."""

    points: np.ndarray
    leg_ends: tuple[int, ...]

    def segment_lengths(self) -> np.ndarray:
        return np.linalg.norm(np.diff(self.points, axis=0), axis=1)


def _grid(workspace: np.ndarray, blocked: np.ndarray, margin: float, step: float) -> tuple[np.ndarray, np.ndarray]:
    """Grid points inside the workspace shrunk by the margin and outside every inflated obstacle.

    Returns the free points (P, 3) and an index volume mapping grid cells to point ids (-1 = not free).
    """
    inner = shrink(workspace, margin)
    axes = [np.arange(inner[0, a], inner[1, a] + 1e-9, step) for a in range(3)]
    mesh = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    flat = mesh.reshape(-1, 3)
    free = ~points_in_boxes(flat, blocked).any(axis=1) if len(blocked) else np.ones(len(flat), dtype=bool)
    ids = np.full(len(flat), -1, dtype=np.int64)
    ids[free] = np.arange(free.sum())
    return flat[free], ids.reshape(mesh.shape[:3])


def _grid_edges(ids: np.ndarray, step: float, radius: float) -> np.ndarray:
    """Pairs of free grid points whose offset is within ``radius`` (each pair once)."""
    reach = int(np.floor(radius / step + 1e-9))
    offsets = [
        (i, j, k)
        for i in range(-reach, reach + 1)
        for j in range(-reach, reach + 1)
        for k in range(-reach, reach + 1)
        if (i, j, k) > (0, 0, 0) and step * np.sqrt(i * i + j * j + k * k) <= radius + 1e-9
    ]
    pairs = []
    nx, ny, nz = ids.shape
    for i, j, k in offsets:
        a = ids[max(0, -i) : nx - max(0, i), max(0, -j) : ny - max(0, j), max(0, -k) : nz - max(0, k)]
        b = ids[max(0, i) : nx + min(0, i), max(0, j) : ny + min(0, j), max(0, k) : nz + min(0, k)]
        both = (a >= 0) & (b >= 0)
        pairs.append(np.stack([a[both], b[both]], axis=1))
    return np.concatenate(pairs) if pairs else np.zeros((0, 2), dtype=np.int64)


def build_roadmap(
    workspace: np.ndarray,
    obstacles: np.ndarray,
    waypoints: np.ndarray,
    margin: float,
    step: float,
    radius: float,
) -> Roadmap:
    """The roadmap for one instance. ``waypoints``: (k, 3), the start-region centre then the target centres."""
    blocked = inflate(obstacles, margin)
    grid, ids = _grid(workspace, blocked, margin, step)
    unique_wp, wp_index = np.unique(np.round(waypoints, 9), axis=0, return_inverse=True)
    points = np.concatenate([grid, unique_wp])
    wp_ids = len(grid) + np.arange(len(unique_wp))
    near = np.linalg.norm(points[None, :, :] - unique_wp[:, None, :], axis=-1) <= radius + 1e-9
    extra = np.array([(w, v) for r, w in enumerate(wp_ids) for v in np.flatnonzero(near[r]) if v != w])
    edges = np.concatenate([_grid_edges(ids, step, radius), extra.reshape(-1, 2)])
    edges = np.unique(np.sort(edges, axis=1), axis=0)
    free = ~segments_hit_boxes(points[edges[:, 0]], points[edges[:, 1]], blocked)
    edges = edges[free]
    lengths = np.linalg.norm(points[edges[:, 0]] - points[edges[:, 1]], axis=1)
    return Roadmap(points, edges, lengths, tuple(int(wp_ids[i]) for i in wp_index.ravel()), blocked)


def _shortest(graph: csr_matrix, source: int, target: int) -> list[int] | None:
    _, pred = dijkstra(graph, directed=False, indices=source, return_predecessors=True)
    if source != target and pred[target] < 0:
        return None
    path = [target]
    while path[-1] != source:
        path.append(int(pred[path[-1]]))
    return path[::-1]


def _simplify(points: np.ndarray, blocked: np.ndarray) -> np.ndarray:
    """Greedy line-of-sight shortcuts: from each kept point jump to the farthest visible later point."""
    kept, i = [0], 0
    while i < len(points) - 1:
        later = np.arange(i + 1, len(points))
        clear = ~segments_hit_boxes(np.repeat(points[i : i + 1], len(later), axis=0), points[later], blocked)
        i = int(later[clear].max()) if clear.any() else i + 1
        kept.append(i)
    return points[kept]


def alternative_routes(roadmap: Roadmap, n_routes: int, penalty: float, max_queries: int | None = None) -> list[Route]:
    """Up to ``n_routes`` distinct routes through the waypoints in order, by penalized re-querying."""
    weights = roadmap.lengths.copy()
    n = len(roadmap.points)
    edge_id = {(int(a), int(b)): e for e, (a, b) in enumerate(roadmap.edges)}
    routes: list[Route] = []
    for _ in range(max_queries or 3 * n_routes):
        graph = csr_matrix((weights, (roadmap.edges[:, 0], roadmap.edges[:, 1])), shape=(n, n))
        legs = [_shortest(graph, a, b) for a, b in zip(roadmap.waypoints[:-1], roadmap.waypoints[1:], strict=True)]
        if any(leg is None for leg in legs):
            break
        for leg in legs:
            for a, b in zip(leg[:-1], leg[1:], strict=True):
                weights[edge_id[(min(a, b), max(a, b))]] *= penalty
        route = _join([_simplify(roadmap.points[leg], roadmap.blocked) for leg in legs])
        if not any(_same(route, r) for r in routes):
            routes.append(route)
        if len(routes) == n_routes:
            break
    return routes


def _join(legs: list[np.ndarray]) -> Route:
    """Concatenate leg polylines (each starts where the previous one ended)."""
    points, ends = [legs[0][:1]], []
    for leg in legs:
        points.append(leg[1:] if len(leg) > 1 else leg[:0])
        ends.append(sum(len(p) for p in points) - 1)
    return Route(np.concatenate(points), tuple(ends))


def _same(a: Route, b: Route) -> bool:
    return a.leg_ends == b.leg_ends and a.points.shape == b.points.shape and np.allclose(a.points, b.points)
