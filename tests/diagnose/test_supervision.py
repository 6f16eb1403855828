"""Post-training data diagnostics by hand: standardised chunk size, pair scale, the formula's R² in D⁺."""

from __future__ import annotations

import numpy as np
import pytest

from lvla.diagnose.supervision import (
    at_step,
    formula_coverage,
    formula_r2,
    gap_table,
    pair_scale,
    quantiles,
    reversed_fraction,
    shuffled_within_contexts,
    standardised_rms,
    supervision,
    within_gap,
)
from lvla.models.processor import Normalizer

NORM = Normalizer(np.zeros((2, 3)), np.full((2, 3), 0.5), np.zeros(9), np.ones(9))  # σ = 0.5 m per (k, axis)


def test_a_chunk_two_sigmas_from_the_mean_has_rms_two():
    origin = np.array([[1.0, 1.0, 1.0]])
    chunk = origin[:, None] + np.array([[[1.0, -1.0, 1.0], [-1.0, 1.0, 1.0]]])  # ±1 m = ±2σ on every entry
    assert standardised_rms(chunk, origin, NORM).tolist() == [2.0]


def test_pair_scale_puts_both_chunks_in_the_satisfying_context():
    positions = {1: np.array([[0.0, 0, 0], [0.5, 0, 0], [1.0, 0, 0]]), 2: np.array([[0.0, 0, 0], [0.0, 2, 0]])}
    at = lambda t, s: positions[t][min(s, len(positions[t]) - 1)]  # noqa: E731
    chunk = lambda t, s: np.stack([at(t, s + 1), at(t, s + 2)])  # noqa: E731
    out = pair_scale([(1, 2)], {1: [0, 1]}, at, chunk, NORM)
    # τ=0: a⁺ offsets (0.5, 0, 0), (1, 0, 0) → z² = 1, 4 → rms √(5/6); a⁻ offsets (0, 2, 0) twice → z² = 16 → √(32/6).
    assert out["rms_pos"][0] == pytest.approx(np.sqrt(5 / 6)) and out["rms_neg"][0] == pytest.approx(np.sqrt(32 / 6))
    # τ=1: p⁺ = (0.5, 0, 0), p⁻ = (0, 2, 0).
    assert out["gap"].tolist() == pytest.approx([0.0, np.hypot(0.5, 2.0)])


def _rows(context, labelled):
    return [(context, f, np.array([[x]])) for f, x in labelled]


def test_formula_r2_is_the_between_formula_share_of_each_context():
    # one context: φ1 → 0, 2; φ2 → 4, 6. Centre 3, total 9+1+1+9 = 20, between 2·(1−3)² + 2·(5−3)² = 16.
    # A context with a single formula carries no information and is not counted.
    samples = _rows((0, 7), [(1, 0.0), (1, 2.0), (2, 4.0), (2, 6.0)]) + _rows((0, 8), [(1, 0.0), (1, 10.0)])
    assert formula_r2(samples) == (pytest.approx(0.8), 1)
    assert formula_r2(_rows((0, 7), [(1, 1.0), (2, 1.0)])) == (pytest.approx(float("nan"), nan_ok=True), 0)


def test_shuffling_keeps_each_contexts_labels():
    samples = _rows((0, 7), [(1, 0.0), (1, 2.0), (2, 4.0), (2, 6.0)]) + _rows((0, 8), [(3, 0.0), (4, 1.0)])
    shuffled = shuffled_within_contexts(samples, seed=0)
    for context in ((0, 7), (0, 8)):
        before = sorted(f for c, f, _ in samples if c == context)
        assert sorted(f for c, f, _ in shuffled if c == context) == before
    assert [x[2].item() for x in shuffled] == [x[2].item() for x in samples]  # chunks stay, labels move
    again = shuffled_within_contexts(samples, seed=0)
    assert [x[1] for x in again] == [x[1] for x in shuffled]  # seeded: the same draw twice


def test_supervision_counts_every_window_and_d_plus_sample():
    positions = {1: np.linspace([0.0, 0, 0], [3.0, 0, 0], 31), 2: np.linspace([0.0, 0, 0], [0.0, 3, 0], 31)}
    d_plus = [
        {"traj_id": 1, "formula_id": 5, "group_id": 0, "window_starts": [0, 10]},
        {"traj_id": 2, "formula_id": 6, "group_id": 0, "window_starts": [0]},
    ]
    out = supervision([(1, 2)], d_plus, positions, stride=10, chunk=2, normalizer=NORM, seed=0)
    assert out["windows"] == 4 and out["d_plus"]["samples"] == 3 and out["d_plus"]["contexts"] == 1
    assert out["d_plus"]["formula_r2"] == pytest.approx(1.0)  # one rollout per formula: R² is 1 (hence the baseline)
    assert out["d_plus"]["tau0"]["samples"] == 2 and out["d_plus"]["combinations"] == 2
    assert quantiles(np.arange(101.0)) == {"q50": 50.0, "q90": 90.0, "q99": 99.0, "max": 100.0}


def test_window_gap_keeps_near_windows_or_each_pairs_closest():
    gap = np.array([0.1, 0.9, 2.0, 1.5, 3.0])
    pair = np.array([0, 0, 0, 1, 1])  # pair 1 has no window within 0.5 m: its closest (1.5 m) stays
    assert within_gap(gap, pair, 0.5).tolist() == [True, False, False, True, False]
    scale = {"gap": gap, "pair": pair, "rms_neg": np.array([1.0, 2.0, 9.0, 6.0, 12.0])}
    (row,) = gap_table(scale, [0.5])
    assert (row["windows_kept"], row["pairs_within"]) == (pytest.approx(0.4), 0.5)
    assert (row["neg_q50"], row["neg_beyond_5_sigma"]) == (pytest.approx(3.5), 0.5)  # a⁻ rms 1 and 6 kept


def test_tau0_r2_counts_only_the_first_window():
    samples = _rows((0, 0), [(1, 0.0), (2, 2.0)]) + _rows((0, 10), [(1, 0.0), (1, 2.0), (2, 1.0)])
    assert [x[0] for x in at_step(samples, 0)] == [(0, 0), (0, 0)]
    assert formula_r2(at_step(samples, 0)) == (pytest.approx(1.0), 1)


def test_formula_coverage_counts_groups_formulas_and_combinations():
    # φ5 labels groups 0 and 1 (twice in group 0), φ6 group 0 only: 2 groups, 2 formulas, 3 combinations.
    rows = [(1, 5, 0), (2, 5, 0), (3, 5, 1), (1, 6, 0)]
    d_plus = [{"traj_id": t, "formula_id": f, "group_id": g} for t, f, g in rows]
    assert formula_coverage(d_plus) == {
        "groups": 2,
        "formulas": 2,
        "combinations": 3,
        "groups_per_formula_median": 1.5,
        "groups_per_formula_max": 2,
    }


def test_reversed_fraction_counts_pairs_whose_reverse_is_preferred_elsewhere():
    # (1 ≻ 2) and (2 ≻ 1) reverse each other (under two formulas); (1 ≻ 3) has no reverse: 2 of 3.
    assert reversed_fraction([(1, 2), (2, 1), (1, 3)]) == pytest.approx(2 / 3)
    assert reversed_fraction([(1, 2)]) == 0.0 and reversed_fraction([]) == 0.0
