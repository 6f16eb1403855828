"""Seeds derived from identities, not order."""

from __future__ import annotations

import numpy as np

from lvla.seeds import derive_seed, rng_for, row_keys, row_uniforms


def test_stable_known_value():
    # pinned: changing the derivation would silently change every artifact of every stage
    assert derive_seed(0, "crate", 3, 1) == 0x975135AC6C16FE16


def test_distinct_per_seed_stage_and_item():
    seeds = {
        derive_seed(0, "crate", 1),
        derive_seed(1, "crate", 1),
        derive_seed(0, "render", 1),
        derive_seed(0, "crate", 2),
        derive_seed(0, "crate", 1, 0),
    }
    assert len(seeds) == 5
    assert all(0 <= s < 2**64 for s in seeds)


def test_generators_repeat():
    assert rng_for(3, "x", "a").random() == rng_for(3, "x", "a").random()


def _splitmix_finalizer(z: int) -> int:
    mask = (1 << 64) - 1
    z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & mask
    z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & mask
    return z ^ (z >> 31)


def test_row_keys_match_a_scalar_derivation():
    # the vectorized uint64 arithmetic against Python's exact integers, for two id columns
    mask, golden = (1 << 64) - 1, 0x9E3779B97F4A7C15
    expected = derive_seed(5, "curate/pre")
    for column in (7, 123):
        expected = _splitmix_finalizer(expected ^ _splitmix_finalizer((column + golden) & mask))
    assert int(row_keys(5, "curate/pre", np.array([7]), np.array([123]))[0]) == expected


def test_a_row_key_ignores_the_other_rows():
    traj, formula = np.arange(50), np.arange(50) % 7
    full = row_keys(1, "s", traj, formula)
    assert np.array_equal(row_keys(1, "s", traj[10:20], formula[10:20]), full[10:20])
    assert len(set(full.tolist())) == 50 and not np.array_equal(full, row_keys(2, "s", traj, formula))


def test_row_uniforms_lie_in_the_unit_interval():
    u = row_uniforms(0, "s", np.arange(10_000))
    assert u.min() >= 0.0 and u.max() < 1.0 and abs(u.mean() - 0.5) < 0.02
