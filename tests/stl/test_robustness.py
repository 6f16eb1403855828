"""Exact robust semantics: hand-computed tables per operator, and agreement with rtamt."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from lvla.stl.parser import parse
from lvla.stl.robustness import robustness, sliding_reduce
from lvla.stl.rtamt_backend import robustness_rtamt
from lvla.stl.syntax import horizon
from tests.stl.strategies import formulas

INF = math.inf
# One trajectory, T = 5:  x >= 2 -> [1, 1, 0, 3, -2],  y >= 1 -> [-1, -1, 1, -1, 2]
X = [3.0, 3.0, 2.0, 5.0, 0.0]
Y = [0.0, 0.0, 2.0, 0.0, 3.0]
Z = [1.0, 1.0, 1.0, 1.0, 1.0]
TRAJ = np.array([list(zip(X, Y, Z, strict=True))])

TABLE = [
    ("x >= 2", 1.0),
    ("x <= 2", -1.0),  # c - x
    ("not(x >= 2)", -1.0),
    ("(x >= 2) and (y >= 1)", -1.0),
    ("(x >= 2) or (y >= 1)", 1.0),
    ("(x >= 2) implies (y >= 1)", -1.0),  # max(-1, -1)
    ("(y >= 1) implies (x >= 2)", 1.0),  # max(1, 1)
    ("eventually[0:0](y >= 1)", -1.0),
    ("eventually[1:3](y >= 1)", 1.0),  # max(-1, 1, -1)
    ("always[1:3](x >= 2)", 0.0),  # min(1, 0, 3)
    ("always[0:4](x >= 2)", -2.0),
    ("eventually[3:6](x >= 2)", 3.0),  # positions 5, 6 lie past the end: ignored
    ("always[3:6](x >= 2)", -2.0),
    ("eventually[5:7](x >= 2)", -INF),  # the whole window past the end
    ("always[5:7](x >= 2)", INF),
    ("always[0:2](eventually[0:1](x >= 2))", 1.0),  # F[0,1] at t=0,1,2 -> 1, 1, 3
    ("eventually[1:2](always[0:2](x >= 2))", 0.0),  # G[0,2] at t=1,2 -> 0, -2
    # until: max over p in [a, b] of min(ρ2(p), min over q in [0, p-1] of ρ1(q))
    ("(x >= 2) until[0:0] (y >= 1)", -1.0),  # p=0: ρ2(0), nothing before
    ("(x >= 2) until[1:3] (y >= 1)", 1.0),  # p=2: min(1, min(1, 1))
    ("(x >= 2) until[2:5] (y >= 1)", 1.0),  # p=2 -> 1, p=3 -> -1, p=4 -> min(2, 0) = 0, p=5 past the end
    ("(x >= 2) until[3:6] (y >= 1)", 0.0),  # p=3 -> -1, p=4 -> 0
    ("(x >= 2) until[5:6] (y >= 1)", -INF),
]


@pytest.mark.parametrize(("text", "rho"), TABLE)
def test_hand_computed(text, rho):
    assert robustness([text], TRAJ)[0, 0] == rho


@pytest.mark.rtamt
@pytest.mark.parametrize(("text", "rho"), TABLE)
def test_hand_computed_matches_rtamt(text, rho):
    assert robustness_rtamt([text], TRAJ)[0, 0] == rho


def test_shape_order_and_texts_or_trees():
    rng = np.random.default_rng(0)
    traj = rng.normal(size=(7, 30, 3))
    texts = ["x >= 0", "eventually[0:9](y <= 0.5)", "always[2:20](z >= -1)"]
    out = robustness(texts, traj)
    assert out.shape == (7, 3) and out.dtype == np.float64
    np.testing.assert_array_equal(out, robustness([parse(t) for t in texts], traj))
    np.testing.assert_array_equal(out[:, 0], traj[:, 0, 0])
    np.testing.assert_array_equal(out[:, 1], (0.5 - traj[:, 0:10, 1]).max(axis=1))


def test_single_sample_trajectory():
    traj = np.array([[[1.0, 2.0, 3.0]]])
    assert robustness(["eventually[0:3](x >= 0.5)"], traj)[0, 0] == 0.5
    assert robustness(["always[1:3](x >= 0.5)"], traj)[0, 0] == INF


def test_threads_do_not_change_values():
    rng = np.random.default_rng(1)
    traj = rng.normal(size=(300, 50, 3)).cumsum(axis=1)
    texts = [f"always[{a}:{a + 9}](eventually[0:{a}](x >= {a / 10}))" for a in range(1, 30)]
    np.testing.assert_array_equal(robustness(texts, traj, threads=1), robustness(texts, traj, threads=2))


def test_signal_vocabulary_and_shape_are_checked():
    with pytest.raises(ValueError, match="vocabulary is x, y"):
        robustness(["z >= 1"], np.zeros((1, 3, 2)), signals=("x", "y"))
    with pytest.raises(ValueError, match=r"shape \(N, T>=1, 3\)"):
        robustness(["x >= 1"], np.zeros((3, 2)))


@given(
    hnp.arrays(np.float64, st.tuples(st.integers(1, 40), st.integers(1, 6)), elements=st.floats(-1e3, 1e3)),
    st.integers(1, 12),
    st.sampled_from([np.maximum, np.minimum]),
)
def test_sliding_reduce_equals_direct(values, width, op):
    length = values.shape[0] - width + 1
    if length < 1:
        return
    expected = np.stack([op.reduce(values[i : i + width], axis=0) for i in range(length)])
    np.testing.assert_array_equal(sliding_reduce(values, width, length, op), expected)


def _trajectories(seed: int, n: int, steps: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return rng.normal(scale=0.4, size=(n, steps, 3)).cumsum(axis=1)


@pytest.mark.rtamt
@settings(max_examples=60)
@given(st.lists(formulas(max_leaves=6, max_b=15), min_size=1, max_size=4), st.integers(2, 40), st.integers(0, 99))
def test_equals_rtamt_on_random_formulas(trees, steps, seed):
    """Random trees and lengths, windows often running past the end: identical values (infinities too)."""
    traj = _trajectories(seed, 3, steps)
    ours, ref = robustness(trees, traj), robustness_rtamt(trees, traj)
    np.testing.assert_allclose(ours, ref, rtol=0, atol=1e-9)
    np.testing.assert_array_equal(np.isposinf(ours), np.isposinf(ref))


@pytest.mark.rtamt
def test_equals_rtamt_on_bank_sized_windows():
    """Long windows (the doubling path) on 300-step flights, as in the benchmark."""
    texts = [
        "always[10:150](eventually[0:40](x >= 0.3))",
        "eventually[0:120](always[5:60](eventually[0:20](y <= -0.2)))",
        "(always[0:90](z <= 2.0)) or (eventually[30:280](always[0:10](x >= 1.0)))",
        "eventually[0:100]((x >= 0.1) and (y <= 0.4))",
        "(x >= -1.0) until[5:200] (always[0:30](z >= 0.5))",
    ]
    traj = _trajectories(7, 6, 300)
    np.testing.assert_array_equal(robustness(texts, traj), robustness_rtamt(texts, traj))


@given(formulas())
def test_horizon_bounds_the_samples_needed(f):
    """ρ at 0 only reads s_0..s_H: changing later samples never changes it."""
    h = horizon(f)
    rng = np.random.default_rng(h)
    traj = rng.normal(size=(2, h + 5, 3))
    changed = traj.copy()
    changed[:, h + 1 :] += 100.0
    np.testing.assert_array_equal(robustness([f], traj), robustness([f], changed))


@pytest.mark.rtamt
def test_backends_agree():
    from lvla.stl.backends import robustness_backend

    traj = _trajectories(3, 4, 50)
    texts = ["eventually[0:20](x >= 0.5)", "(y <= 0.0) until[2:30] (z >= 0.2)"]
    np.testing.assert_array_equal(
        robustness_backend("vectorized")(texts, traj), robustness_backend("rtamt")(texts, traj)
    )
    with pytest.raises(ValueError, match="choose 'vectorized' or 'rtamt'"):
        robustness_backend("fast")
