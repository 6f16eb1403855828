"""Per-rollout outcomes and summaries on hand-built rollouts."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from lvla.evaluate.metrics import bootstrap_ci, ordered_visits, paired_difference, summarize

A = np.array([[[1.0, 1.0, 1.0], [2.0, 2.0, 2.0]]])  # target box A: [1, 2]^3
B = np.array([[[4.0, 1.0, 1.0], [5.0, 2.0, 2.0]]])  # target box B: x in [4, 5]
BOTH = np.concatenate([A, B])


def _path(*points: tuple[float, float, float]) -> np.ndarray:
    return np.array(points, dtype=float)


def test_ordered_visits_requires_the_prescribed_order():
    a_then_b = _path((0, 1.5, 1.5), (1.5, 1.5, 1.5), (3, 1.5, 1.5), (4.5, 1.5, 1.5))
    b_then_a = a_then_b[[0, 3, 2, 1]]
    assert ordered_visits(a_then_b, BOTH)
    assert not ordered_visits(b_then_a, BOTH)
    assert ordered_visits(b_then_a, BOTH[::-1])


def test_a_revisit_counts_and_one_sample_cannot_serve_two_targets():
    b_a_b = _path((4.5, 1.5, 1.5), (1.5, 1.5, 1.5), (4.5, 1.5, 1.5))
    assert ordered_visits(b_a_b, BOTH)
    # The same box twice in a row (a task that returns to a region) needs two samples inside it.
    assert not ordered_visits(_path((1.5, 1.5, 1.5)), np.concatenate([A, A]))
    assert ordered_visits(_path((1.5, 1.5, 1.5), (1.6, 1.5, 1.5)), np.concatenate([A, A]))


def test_box_faces_count_as_inside():
    assert ordered_visits(_path((2.0, 1.0, 1.5)), A)
    assert not ordered_visits(_path((2.0 + 1e-9, 1.0, 1.5)), A)


def _rollouts(rho, task, collision, split="seen"):
    n = len(rho)
    rho = np.asarray(rho, dtype=float)
    return pd.DataFrame({"entry_id": np.arange(n), "start": 0, "split": split, "rho": rho, "stl_sat": rho >= 0,
                         "nl_task": task, "collision": collision,
                         "safe": np.asarray(task) & ~np.asarray(collision)})  # fmt: skip


def test_summary_counts_zero_robustness_as_satisfied():
    frame = _rollouts([0.0, -0.5, 1.5, 2.0], [True, True, False, True], [False, True, False, False])
    m = summarize(frame, seed=0, resamples=2000, level=0.95)["seen"]
    assert m["rollouts"] == 4
    assert m["stl_sat"] == 75.0  # ρ = 0 satisfies
    assert m["nl_task"] == 75.0 and m["collision"] == 25.0 and m["safe"] == 50.0
    assert m["rho_mean"] == pytest.approx(0.75) and m["rho_min"] == -0.5
    assert m["rho_std"] == pytest.approx(np.std([0.0, -0.5, 1.5, 2.0]))
    for rate in ("stl_sat", "nl_task", "collision", "safe"):
        lo, hi = m[f"{rate}_ci"]
        assert 0.0 <= lo <= m[rate] <= hi <= 100.0


def test_summary_is_per_split():
    frame = pd.concat([_rollouts([1.0], [True], [False], "seen"), _rollouts([-1.0], [False], [True], "unseen")])
    out = summarize(frame, seed=0, resamples=2000, level=0.95)
    assert sorted(out) == ["seen", "unseen"] and out["seen"]["stl_sat"] == 100.0 and out["unseen"]["stl_sat"] == 0.0


def test_bootstrap_of_a_constant_is_the_constant():
    assert bootstrap_ci([1.0] * 20, seed=3, resamples=2000, level=0.95) == (1.0, 1.0)


def test_bootstrap_covers_the_normal_approximation_of_a_proportion():
    values = np.r_[np.ones(300), np.zeros(700)]  # p = 0.3, se = sqrt(0.21 / 1000) = 0.01449
    lo, hi = bootstrap_ci(values, seed=1, resamples=4000, level=0.95)
    assert lo == pytest.approx(0.3 - 1.96 * 0.01449, abs=0.004)
    assert hi == pytest.approx(0.3 + 1.96 * 0.01449, abs=0.004)
    assert bootstrap_ci(values, seed=1, resamples=4000, level=0.95) == (lo, hi)  # seeded


def test_paired_difference_matches_on_entry_and_start():
    a = _rollouts([1.0, 1.0, -1.0, 1.0], [True] * 4, [False] * 4)
    b = _rollouts([-1.0, 1.0, -1.0, -1.0], [True] * 4, [False] * 4).iloc[::-1]  # order must not matter
    out = paired_difference(a, b, seed=0, column="stl_sat", resamples=2000, level=0.95)
    assert out["pairs"] == 4 and out["difference"] == 50.0
    assert out["ci"][0] <= 50.0 <= out["ci"][1]
