"""Seeds derived from identities, not order."""

from __future__ import annotations

from lvla.seeds import derive_seed, rng_for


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
