"""Closed-loop rollouts: outcomes, seeding, and batched against one-by-one."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import torch

from lvla.evaluate.rollout import Entry, EvalConfig, rollout_warehouse
from lvla.evaluate.tables import ROLLOUTS_SCHEMA, rollouts_table
from lvla.models.policy import Policy
from lvla.models.processor import Normalizer, Processor
from lvla.sim.model import complete_mjcf
from tests.defaults import sim_config
from tests.models.test_policy import SMALL
from tests.sim.scenes import one_box

NORM = Normalizer(
    (0.0, 0.0, 0.0), (0.3, 0.3, 0.1), (5.0, 4.0, 1.5, 0, 1, 0, 0, 0, 100), (2.0, 2.0, 0.5, 1, 1, 1, 1, 1, 100)
)
SETTINGS = EvalConfig(episode_steps=20, actions_per_query=6, resolution=32, sim=sim_config(sigma_w=0.02))
GOAL = np.array([[[2.2, 3.7, 1.0], [2.6, 4.3, 1.5]]])  # the target in front of the red crate


def _entry(entry_id: int, n: int, formula: str = "always[0:20](z >= 0.5)") -> Entry:
    starts = np.array([[1.0, 4.0 + 0.05 * i, 1.4] for i in range(n)])
    return Entry(
        entry_id,
        "seen",
        1,
        formula,
        "fly to the front of the red crate",
        GOAL,
        starts,
        tuple(100 * entry_id + i for i in range(n)),
    )


@pytest.fixture(scope="module")
def setup():
    torch.manual_seed(0)
    policy = Policy(SMALL)
    return policy, Processor(SMALL, NORM), complete_mjcf(one_box())


def _roll(setup, entries):
    policy, processor, xml = setup
    with torch.no_grad():
        return rollout_warehouse(policy, processor, xml, one_box(), entries, SETTINGS, ("x", "y", "z"))


def test_batched_rollouts_equal_one_by_one(setup):
    entries = [_entry(1, 3), _entry(2, 2, "eventually[0:10](x >= 1.2)")]
    batched = _roll(setup, entries)
    alone = [
        r
        for e in entries
        for i in range(len(e.starts))
        for r in _roll(
            setup,
            [
                Entry(
                    e.entry_id,
                    e.split,
                    e.task_id,
                    e.formula,
                    e.instruction,
                    e.targets,
                    e.starts[i : i + 1],
                    e.seeds[i : i + 1],
                )
            ],
        )
    ]
    assert len(batched) == len(alone) == 5
    for b, a in zip(batched, alone, strict=True):
        assert (b["entry_id"], b["seed"]) == (a["entry_id"], a["seed"])
        # Batched matrix products may sum in another order: equal up to float32 rounding, carried 20 steps.
        np.testing.assert_allclose(b["trajectory"], a["trajectory"], atol=1e-4)
        assert b["rho"] == pytest.approx(a["rho"], abs=1e-4)
        for flag in ("stl_sat", "nl_task", "collision", "safe"):
            assert b[flag] == a[flag]


def test_rollout_shape_seeds_and_outcomes(setup):
    records = _roll(setup, [_entry(1, 2)])
    for r in records:
        assert r["trajectory"].shape == (SETTINGS.episode_steps + 1, 3)
        assert r["stl_sat"] == (r["rho"] >= 0)
        assert r["safe"] == (r["nl_task"] and not r["collision"])
        assert (r["first_collision"] >= 0) == r["collision"]
    # Different seeds give different disturbances and noise; the same seed gives the same rollout.
    assert not np.allclose(records[0]["trajectory"][1:], records[1]["trajectory"][1:])
    again = _roll(setup, [_entry(1, 2)])
    np.testing.assert_array_equal(records[0]["trajectory"], again[0]["trajectory"])


def test_noise_scale_zero_makes_the_flight_depend_on_the_seed_only_through_the_disturbance(setup):
    policy, processor, xml = setup
    still = EvalConfig(20, 6, 32, sim_config(sigma_w=0.0), noise_scale=0.0)  # no disturbance, ε = 0
    with torch.no_grad():
        records = rollout_warehouse(policy, processor, xml, one_box(), [_entry(1, 2)], still, ("x", "y", "z"))
        drawn = rollout_warehouse(
            policy, processor, xml, one_box(), [_entry(1, 2)], replace(still, noise_scale=1.0), ("x", "y", "z")
        )
    # starts 0.05 m apart: with ε = 0 the untrained policy gives both nearly the same offsets, so the flights stay
    # 0.05 m apart
    gap = records[1]["trajectory"] - records[0]["trajectory"]
    np.testing.assert_allclose(gap, np.broadcast_to([0.0, 0.05, 0.0], gap.shape), atol=2e-3)
    drawn_gap = drawn[1]["trajectory"] - drawn[0]["trajectory"]
    assert np.abs(drawn_gap - [0.0, 0.05, 0.0]).max() > 0.01  # each seed's own ε moves them apart


def test_rollouts_table_has_the_schema_and_sorts(setup):
    records = _roll(setup, [_entry(2, 1), _entry(1, 2)])
    table = rollouts_table(records)
    assert table.schema == ROLLOUTS_SCHEMA
    assert table.column("entry_id").to_pylist() == [1, 1, 2] and table.column("start").to_pylist() == [0, 1, 0]


class StraightAhead(torch.nn.Module):
    """A scripted policy: every chunk flies +x at 0.1 m per step from wherever the drone is."""

    def __init__(self) -> None:
        super().__init__()
        self.cfg = SMALL

    def sample_actions(self, batch: dict, noise: torch.Tensor, guidance: float = 1.0) -> torch.Tensor:
        k = torch.arange(1, self.cfg.chunk + 1, dtype=torch.float32)
        offsets = torch.zeros(noise.shape)
        offsets[:, :, 0] = 0.1 * k / NORM.action_std[0]
        return offsets


def test_collision_task_and_robustness_at_known_steps():
    exact = EvalConfig(episode_steps=20, actions_per_query=6, resolution=32, sim=sim_config(sigma_w=0.0))
    entry = Entry(
        7,
        "seen",
        1,
        "eventually[0:20](x >= 2.5)",
        "fly to the front of the red crate",
        GOAL,
        np.array([[2.05, 4.0, 1.4]]),
        (3,),
    )
    (r,) = rollout_warehouse(
        StraightAhead(), Processor(SMALL, NORM), complete_mjcf(one_box()), one_box(), [entry], exact, ("x", "y", "z")
    )
    np.testing.assert_allclose(r["trajectory"][:, 0], 2.05 + 0.1 * np.arange(21), atol=1e-6)
    # The cylinder (r = 0.2) touches the box face x = 3.0 once the centre passes 2.8: at x = 2.85, step 8,
    # the 8th executed action (index 7).
    assert r["collision"] and r["first_collision"] == 7
    assert r["nl_task"]  # it flew through the goal box in front of the crate (x 2.2 .. 2.6)
    assert not r["safe"]
    assert r["rho"] == pytest.approx(2.05 + 0.1 * 20 - 2.5)  # max over t <= 20 of x_t - 2.5
    assert r["stl_sat"]
