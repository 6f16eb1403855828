"""A demo flight is eval's rollout: the same record, and the states it draws from are the ones flown."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from lvla.demo.flight import fly_rollout, rho_so_far
from lvla.stl.robustness import robustness
from tests.evaluate.test_rollout import SETTINGS, _entry, _roll, setup  # noqa: F401 (the module fixture)
from tests.sim.scenes import one_box

SIGNALS = ("x", "y", "z")


def _fly(setup, entries, which):  # noqa: F811
    policy, processor, xml = setup
    return fly_rollout("small", policy, processor, xml, one_box(), entries, which, SETTINGS, SIGNALS)


def test_a_replayed_rollout_has_the_record_eval_writes(setup):  # noqa: F811
    entries = [_entry(1, 3), _entry(2, 2, "eventually[0:10](x >= 1.2)")]
    records = _roll(setup, entries)
    for entry_id, start in [(1, 0), (1, 2), (2, 1)]:
        flight = _fly(setup, entries, (entry_id, start))
        want = next(r for r in records if (r["entry_id"], r["start"]) == (entry_id, start))
        for key in ("rho", "stl_sat", "nl_task", "collision", "seed", "first_collision"):
            assert flight.record[key] == want[key], key
        np.testing.assert_array_equal(flight.positions, want["trajectory"])
        np.testing.assert_array_equal(flight.record["trajectory"], want["trajectory"])


def test_the_flight_keeps_every_step_and_chunk(setup):  # noqa: F811
    flight = _fly(setup, [_entry(1, 1)], (1, 0))
    steps = SETTINGS.episode_steps
    assert flight.states.shape == (steps + 1, 4) and flight.collisions.shape == (steps,)
    assert [at for at, _ in flight.queries] == list(range(0, steps, SETTINGS.actions_per_query))
    assert flight.chunk_at(0) is flight.queries[0][1] and flight.chunk_at(steps - 1) is flight.queries[-1][1]
    assert flight.queries[0][1].shape == (setup[0].cfg.chunk, 3)


def test_a_rollout_not_flown_is_refused(setup):  # noqa: F811
    with pytest.raises(ValueError, match="no rollout"):
        _fly(setup, [_entry(1, 1)], (1, 3))


def test_rho_so_far_holds_the_flight_at_each_step():
    positions = np.column_stack([np.linspace(0.0, 3.0, 31), np.zeros(31), np.ones(31)])
    rho = rho_so_far("eventually[0:30](x >= 2.0)", positions, SIGNALS)
    # Held at step t the drone stays at x_t, so ρ = max_{s<=t} x_s − 2 = x_t − 2 (x increases by 0.1 a step).
    np.testing.assert_allclose(rho, positions[:, 0] - 2.0, atol=1e-12)
    assert rho[-1] == robustness(["eventually[0:30](x >= 2.0)"], positions[None], SIGNALS)[0, 0]
    assert torch.get_num_threads() >= 1
