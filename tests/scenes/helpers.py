"""Shared helpers for the scenes tests: an independent checker of every warehouse invariant."""

from __future__ import annotations

import itertools

import numpy as np

from lvla.scenes.model import SceneConfig, Warehouse
from lvla.scenes.warehouse import PALETTE

TOL = 1e-9


def linf_gap(a: np.ndarray, b: np.ndarray) -> float:
    """L-inf distance of boxes a, b of shape (2, d); negative when they overlap."""
    return float(np.max(np.maximum(b[0] - a[1], a[0] - b[1])))


def check_invariants(w: Warehouse, spec: SceneConfig) -> None:
    """Assert the whole data contract of one generated warehouse."""
    c = spec.clearance
    room = np.array([w.workspace_lo, w.workspace_hi])
    shrunk = room + np.array([[c] * 3, [-c] * 3])
    assert np.allclose(room, [[0, 0, 0], spec.workspace])
    boxes = w.obstacle_boxes
    assert boxes.shape == (len(w.obstacles), 2, 3)
    counts = {kind: sum(o.kind == kind for o in w.obstacles) for kind in ("shelf", "crate", "pallet", "table")}
    for kind, (lo, hi) in {
        "shelf": spec.n_shelves,
        "crate": spec.n_crates,
        "pallet": spec.n_pallets,
        "table": spec.n_tables,
    }.items():
        assert lo <= counts[kind] <= hi
    names = [o.name for o in w.obstacles]
    assert len(set(names)) == len(names)
    for o, box in zip(w.obstacles, boxes, strict=True):
        assert o.name == f"{o.color} {o.kind}" and o.rgba == PALETTE[o.color]
        assert box[0][2] == 0.0 and np.all(box[0] < box[1])
        assert np.all(box[0] >= room[0] - TOL) and np.all(box[1] <= room[1] + TOL)
    for a, b in itertools.combinations(boxes, 2):
        assert linf_gap(a[:, :2], b[:, :2]) >= spec.min_gap - TOL  # footprints disjoint, with an aisle
    start = w.start_box
    assert np.allclose(start[1] - start[0], 2 * np.asarray(spec.start_half))
    assert abs(start[0][2] - c) < TOL
    _assert_clear(start, boxes, shrunk, c)
    pad = w.targets[w.start_pad_id]
    assert w.start_pad_id == 0 and pad.anchor == -1 and pad.name == "the start pad"
    assert np.array_equal(np.array([pad.lo, pad.hi]), start)
    assert spec.n_targets[0] <= len(w.targets) <= spec.n_targets[1]
    for t in w.targets[1:]:
        assert 0 <= t.anchor < len(w.obstacles) and w.obstacles[t.anchor].name in t.name
        box = np.array([t.lo, t.hi])
        assert np.allclose(box[1] - box[0], 2 * np.asarray(spec.target_half))
        _assert_clear(box, boxes, shrunk, c)
    centres = w.target_centres
    for i, j in itertools.combinations(range(len(centres)), 2):
        assert np.linalg.norm(centres[i] - centres[j]) >= spec.min_target_separation - TOL


def _assert_clear(box: np.ndarray, obstacles: np.ndarray, shrunk: np.ndarray, clearance: float) -> None:
    assert np.all(box[0] >= shrunk[0] - TOL) and np.all(box[1] <= shrunk[1] + TOL)
    for obstacle in obstacles:
        assert linf_gap(box, obstacle) >= clearance - TOL
