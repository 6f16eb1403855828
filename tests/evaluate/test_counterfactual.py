"""The swapped-formula counterfactual: another formula of the same split, seeded by the entry; scored on its own."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import torch

from lvla.evaluate.counterfactual import reads_formula, swapped_count, swapped_entries
from lvla.evaluate.rollout import Entry
from lvla.models.policy import Policy
from lvla.models.processor import Processor
from lvla.sim.model import complete_mjcf
from lvla.stl.robustness import robustness
from tests.evaluate.test_rollout import NORM, _entry, _roll, setup  # noqa: F401  (the module's policy fixture)
from tests.models.test_policy import SMALL
from tests.sim.scenes import one_box

BOX = np.zeros((1, 2, 3))


def _e(entry_id: int, split: str, formula: str) -> Entry:
    return Entry(entry_id, split, 1, formula, "fly", BOX, np.zeros((1, 3)), (entry_id,))


ENTRIES = {
    0: [_e(1, "seen", "a"), _e(2, "seen", "b")],
    3: [_e(3, "seen", "c"), _e(4, "unseen", "d"), _e(5, "unseen", "d"), _e(6, "lonely", "e")],
}


def test_each_entry_is_given_another_formula_of_its_own_split():
    out = swapped_entries(ENTRIES, seed=0)
    flat = [e for env in sorted(out) for e in out[env]]
    assert [e.entry_id for e in flat] == [1, 2, 3, 4, 5, 6]  # same entries, same warehouses, same order
    for e in flat[:3]:
        assert e.given_formula in {"a", "b", "c"} - {e.formula} and e.prompt_formula == e.given_formula
    # "d" is the split's only formula: nothing else to give, so they keep their own (and are not counted).
    assert all(e.given_formula is None and e.prompt_formula == e.formula for e in flat[3:])
    assert swapped_count(out) == {"lonely": 0, "seen": 3, "unseen": 0}


def test_the_swap_is_seeded_by_the_entry_alone():
    a, b = swapped_entries(ENTRIES, seed=0), swapped_entries({3: ENTRIES[3], 0: ENTRIES[0]}, seed=0)
    assert [e.given_formula for e in a[0]] == [e.given_formula for e in b[0]]
    draws = {
        tuple(e.given_formula for env in sorted(o) for e in o[env][:2])
        for o in (swapped_entries(ENTRIES, seed=s) for s in range(20))
    }
    assert len(draws) > 1  # the global seed changes the draw


def test_rollouts_fly_the_given_formula_and_are_scored_on_their_own(setup):  # noqa: F811
    own = _entry(1, 2, "always[0:20](z >= 0.5)")
    other = "eventually[0:10](x >= 1.2)"
    swapped = _roll(setup, [replace(own, given_formula=other)])
    as_if_own = _roll(setup, [replace(own, formula=other)])
    reference = _roll(setup, [own])
    for s, a, r in zip(swapped, as_if_own, reference, strict=True):
        np.testing.assert_allclose(s["trajectory"], a["trajectory"], atol=1e-6)  # the policy read the given φ
        assert not np.allclose(s["trajectory"], r["trajectory"], atol=1e-6)  # ... and it changes the flight
        rho = float(robustness([own.formula], np.asarray(s["trajectory"])[None], ("x", "y", "z"))[0, 0])
        assert s["rho"] == rho and s["stl_sat"] == (rho >= 0)  # scored on the entry's own φ


def test_an_stl_blind_policy_flies_its_swapped_rollouts_bit_for_bit_as_its_own():
    # Why eval@<method> does not fly them again for spec_input none (reads_formula).
    torch.manual_seed(0)
    cfg = replace(SMALL, spec_input="none")
    blind = (Policy(cfg), Processor(cfg, NORM), complete_mjcf(one_box()))
    own = _entry(1, 2, "always[0:20](z >= 0.5)")
    swapped = _roll(blind, [replace(own, given_formula="eventually[0:10](x >= 1.2)")])
    for s, r in zip(swapped, _roll(blind, [own]), strict=True):
        np.testing.assert_array_equal(s["trajectory"], r["trajectory"])
        assert s["rho"] == r["rho"]
    assert not reads_formula("none") and reads_formula("graph") and reads_formula("text")
