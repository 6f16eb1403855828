"""Per-rollout outcomes and summaries on hand-built rollouts."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from lvla.evaluate.metrics import (
    bootstrap_ci,
    conditioning,
    mcnemar_exact,
    ordered_visits,
    paired_difference,
    summarize,
)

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
    return pd.DataFrame(
        {
            "entry_id": np.arange(n),
            "start": 0,
            "split": split,
            "rho": rho,
            "stl_sat": rho >= 0,
            "nl_task": task,
            "collision": collision,
            "safe": np.asarray(task) & ~np.asarray(collision),
        }
    )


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
    assert (out["a_only"], out["b_only"]) == (2, 0) and out["mcnemar_p"] == 0.5  # 2 · P(X ≤ 0 | n=2) = 2/4


def test_exact_mcnemar_by_hand():
    # 1 vs 5 discordant pairs: p = 2 · (C(6,0) + C(6,1)) / 2⁶ = 2 · 7/64.
    a = np.array([True] * 1 + [False] * 5 + [True] * 4 + [False] * 3)
    b = np.array([False] * 1 + [True] * 5 + [True] * 4 + [False] * 3)
    assert mcnemar_exact(a, b) == {"a_only": 1, "b_only": 5, "mcnemar_p": 14 / 64}
    assert mcnemar_exact(b, a)["mcnemar_p"] == 14 / 64  # symmetric
    assert mcnemar_exact(a, a) == {"a_only": 0, "b_only": 0, "mcnemar_p": 1.0}  # no discordant pair: no evidence
    assert mcnemar_exact(np.ones(3, bool), np.zeros(3, bool))["mcnemar_p"] == 0.25  # 2 · 1/8


def test_conditioning_gap_is_own_minus_swapped_on_the_same_rollouts():
    own = pd.concat(
        [
            _rollouts([1.0, 1.0, -1.0], [True] * 3, [False] * 3, "seen"),
            _rollouts([1.0, -1.0], [True] * 2, [False] * 2, "unseen"),
        ]
    )
    swapped = pd.concat(
        [
            _rollouts([-1.0, 1.0, -1.0], [True] * 3, [False] * 3, "seen"),
            _rollouts([1.0, -1.0], [True] * 2, [False] * 2, "unseen"),
        ]
    )
    out = conditioning(own, swapped, seed=0, resamples=500, level=0.95)
    seen = out["seen"]
    assert seen["stl_sat"] == pytest.approx(200 / 3) and seen["swapped_stl_sat"] == pytest.approx(100 / 3)
    assert seen["gap"]["difference"] == pytest.approx(100 / 3) and seen["gap"]["pairs"] == 3
    assert (seen["gap"]["a_only"], seen["gap"]["b_only"]) == (1, 0)
    assert out["unseen"]["gap"]["difference"] == 0.0 and out["unseen"]["gap"]["mcnemar_p"] == 1.0
