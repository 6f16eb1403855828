"""Closed loop: bit-identical to the eval's rollouts; outcomes per rollout and by task family; variants."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from lvla.diagnose.closedloop import closed_loop, eval_match, rollouts
from lvla.diagnose.inputs import Demo, entry_subset
from lvla.diagnose.outcomes import analyse, by_family, demo_reference, speed_bins
from lvla.diagnose.settings import DiagnoseConfig, Variant, parse_variants
from lvla.errors import ParamsError
from lvla.evaluate.rollout import Entry, rollout_warehouse
from lvla.evaluate.tables import rollouts_table
from lvla.models.policy import Policy
from lvla.models.processor import Processor
from lvla.sim.model import complete_mjcf
from lvla.stl.robustness import robustness
from tests.diagnose.helpers import CFG, GOAL, PAD, inputs, settings, straight
from tests.sim.scenes import one_box
from tests.train.toy import NORM


def _entry(entry_id: int, n: int, task_id: int = 0) -> Entry:
    starts = np.array([[1.0, 4.0 + 0.05 * i, 1.4] for i in range(n)])
    targets = GOAL[None] if task_id == 0 else np.stack([GOAL, PAD])
    return Entry(
        entry_id,
        "seen",
        task_id,
        "always[0:20](z >= 0.5)",
        "fly to the front of the red crate",
        targets,
        starts,
        tuple(100 * entry_id + i for i in range(n)),
    )


@pytest.fixture(scope="module")
def policy():
    torch.manual_seed(0)
    return Policy(CFG).eval(), Processor(CFG, NORM)


def test_the_instrumented_loop_is_bit_identical_to_the_eval(policy):
    s, entries = settings(steps=12, apq=4, sigma_w=0.02), [_entry(1, 2), _entry(2, 1, task_id=1)]
    with torch.no_grad():
        ref = rollout_warehouse(*policy, complete_mjcf(one_box()), one_box(), entries, s, ("x", "y", "z"))
    mine = rollouts(*policy, complete_mjcf(one_box()), one_box(), entries, s)
    assert [(r["entry_id"], r["start"]) for r in mine] == [(r["entry_id"], r["start"]) for r in ref]
    for a, b in zip(mine, ref, strict=True):
        np.testing.assert_array_equal(a["trajectory"], b["trajectory"])
        assert bool(a["collisions"].any()) == b["collision"]
    assert mine[0]["chunks"].shape == (3, CFG.chunk, 3) and mine[0]["query_steps"].tolist() == [0, 4, 8]
    np.testing.assert_array_equal(mine[0]["commands"][1:5], mine[0]["chunks"][0, :4])
    match = eval_match([r | {"env_id": 0} for r in mine], rollouts_table(ref))
    assert match == {"rollouts": 3, "max_abs_trajectory_difference_m": 0.0, "outcomes_differing": 0}


def test_variants_change_one_thing(policy):
    cfg = DiagnoseConfig(settings(steps=8, apq=4, sigma_w=0.02), 0, ("x", "y", "z"))
    ins = inputs({}, {0: [_entry(1, 1)]})
    base = closed_loop(*policy, ins, ins.entries, cfg)
    (still,) = closed_loop(*policy, ins, ins.entries, cfg, Variant("noise=0", noise_scale=0.0))
    (calm,) = closed_loop(*policy, ins, ins.entries, cfg, Variant("sigma_w=0", sigma_w=0.0))
    (short,) = closed_loop(*policy, ins, ins.entries, cfg, Variant("apq=2", actions_per_query=2))
    assert base[0]["family"] == "reach" and base[0]["env_id"] == 0
    own = robustness([base[0]["formula"]], base[0]["trajectory"][None], cfg.signals)[0, 0]
    assert base[0]["rho"] == pytest.approx(float(own))
    assert not np.array_equal(still["trajectory"], base[0]["trajectory"])
    assert not np.array_equal(calm["trajectory"], base[0]["trajectory"])  # the disturbance is gone
    assert Variant("sigma_w=0", sigma_w=0.0).settings(cfg.eval, CFG.chunk).sim.sigma_w == 0.0
    assert short["query_steps"].tolist() == [0, 2, 4, 6]
    assert [v.name for v in parse_variants("apq=10, sigma_w=0,noise=0.5")] == ["apq=10", "sigma_w=0", "noise=0.5"]
    assert parse_variants("noise=0.5")[0].noise_scale == 0.5 and parse_variants("") == ()
    for bad in ("heading=clean", "apq=x", "noise=-1"):
        with pytest.raises(ParamsError):
            parse_variants(bad)
    with pytest.raises(ParamsError, match="actions per query"):
        Variant("apq=99", actions_per_query=99).settings(cfg.eval, CFG.chunk)


def _record(
    family: str, task_id: int, trajectory: np.ndarray, targets: np.ndarray, hit: int = -1, rho: float = 0.5
) -> dict:
    n = len(trajectory) - 1
    flags = np.zeros(n, dtype=bool)
    touched = [()] * n
    if hit >= 0:
        flags[hit:] = True
        touched = [() if i < hit else ("obstacle",) for i in range(n)]
    return {
        "env_id": 0,
        "entry_id": task_id,
        "start": 0,
        "split": "seen",
        "task_id": task_id,
        "family": family,
        "targets": targets,
        "trajectory": trajectory,
        "commands": trajectory,
        "collisions": flags,
        "touched": touched,
        "rho": rho,
    }


def test_outcomes_per_rollout_and_by_family():
    path = straight((1.0, 4.0, 1.4), (2.4, 4.0, 1.25), 21)  # x = 1 + 0.07 i: in the goal (x >= 2.2) from sample 18
    away = straight((1.0, 4.0, 1.4), (1.0, 2.0, 1.4), 21)
    rows = [
        analyse(_record("reach", 0, path, GOAL[None]), 11, 10.0),
        analyse(_record("reach", 0, away, GOAL[None], hit=4, rho=-0.1), 11, 10.0),
        analyse(_record("reach_two", 1, path, np.stack([GOAL, PAD])), 11, 10.0),
    ]
    assert rows[0]["nl_task"] and rows[0]["visit_steps"] == [18] and rows[0]["first_target_min_step"] == 18
    assert rows[0]["first_target_min_dist"] == 0.0 and not rows[0]["collision"]
    assert rows[1]["first_collision"] == 4 and rows[1]["first_hit"] == ["obstacle"]
    assert rows[1]["stage_at_collision"] == 0 and rows[1]["first_target_min_step"] == 0
    assert not rows[2]["nl_task"] and rows[2]["stages_done"] == 1 and rows[2]["first_target_reached"]
    assert rows[0]["mean_cmd_speed"] == pytest.approx(np.linalg.norm([1.4, 0, -0.15]) / 2.0)
    s = by_family(rows)
    assert s["all"]["rollouts"] == 3 and s["all"]["nl_task"] == pytest.approx(33.33)
    assert s["reach"]["nl_task"] == 50.0 and s["reach"]["collision"] == 50.0 and s["reach"]["stl_sat"] == 50.0
    assert s["reach"]["first_collision_with"] == {"obstacle": 1} and s["reach"]["first_collision_step"]["median"] == 4
    assert (s["reach_two"]["stage_1"], s["reach_two"]["stage_2"], s["reach_two"]["stage_2_given_1"]) == (
        100.0,
        0.0,
        0.0,
    )
    assert s["all"]["first_target_reach"] == pytest.approx(66.67) and "reverse_two" not in s
    rows[2]["split"] = "unseen_param"
    s = by_family(rows)
    assert (s["split_seen"]["rollouts"], s["split_seen"]["nl_task"]) == (2, 50.0)
    assert (s["split_unseen_param"]["rollouts"], s["split_unseen_param"]["nl_task"]) == (1, 0.0)


def test_demo_reference_and_speed_bins():
    d = Demo(0, 0, 0, "reach", straight((1.0, 4.0, 1.4), (2.4, 4.0, 1.4), 15), GOAL[None])
    ref = demo_reference({0: d}, 30, 10.0)
    assert ref["longest"] == {(0, 0): 15}
    bins = ref["speed_bins"]["reach"]
    assert len(bins) == 3 and bins[0] == pytest.approx(1.0) and bins[2] == 0.0  # at rest after its end
    assert ref["first_visit_step"]["reach"]["median"] == 12  # x = 1 + 0.1 i >= 2.2
    np.testing.assert_allclose(speed_bins(np.zeros((21, 3)), 10.0), [0.0, 0.0])


def test_entry_subset_is_round_robin_over_families():
    entries = {0: [_entry(1, 1), _entry(2, 1), _entry(3, 1, task_id=1)], 1: [_entry(4, 1, task_id=5)]}
    ins = inputs({}, entries)
    picked = entry_subset(ins, 3)
    assert {env: [e.entry_id for e in es] for env, es in picked.items()} == {0: [1, 3], 1: [4]}
    assert entry_subset(ins, None) is ins.entries
    from dataclasses import replace

    mixed = inputs({}, {0: [_entry(1, 1), replace(_entry(2, 1), split="unseen_parameter")], 1: [_entry(4, 1)]})
    only = entry_subset(mixed, None, "unseen_parameter")
    assert {env: [e.entry_id for e in es] for env, es in only.items()} == {0: [2]}  # warehouse 1 has none
    assert {env: [e.entry_id for e in es] for env, es in entry_subset(mixed, 1, "seen").items()} == {0: [1]}
    with pytest.raises(ParamsError, match="no evaluation entries of split 'unseen'; known: seen, unseen_parameter"):
        entry_subset(mixed, None, "unseen")
