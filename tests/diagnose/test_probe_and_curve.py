"""Grounding probes on stub and real policies; the learning curve logged at the snapshots' steps."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import torch

from lvla.diagnose.curve import curve, curve_metrics, snapshot_step, write_curve_csv
from lvla.diagnose.probe import probe, tau0_keys
from lvla.diagnose.sampling import sample_chunks
from lvla.models.policy import Policy
from lvla.models.processor import Processor
from lvla.tracking import NullTracker, stage_tracker
from tests.diagnose.helpers import CFG, Blind, frame_set, scenes
from tests.train.toy import NORM


def test_a_policy_that_ignores_images_and_scene_has_zero_sensitivity_to_them():
    demos, meta = frame_set()
    keys = tau0_keys(demos, meta, per_task=5, seed=0)
    assert keys.tolist() == [[t, 0] for t in range(6)]
    out = probe(Blind(), Processor(CFG, NORM), demos, meta, scenes(), keys, None, seed=0)
    assert out["frames"] == 6 and out["k"] == CFG.chunk - 1
    assert out["resample_noise"]["delta_k5_m"]["mean"] > 0
    assert out["swap_images"]["delta_k5_m"]["max"] == 0.0 and out["swap_images"]["relative_to_noise"] == 0.0
    assert out["swap_images"]["other_warehouse"] == 100.0
    assert out["swap_scene"]["delta_k5_m"]["max"] == 0.0
    assert out["swap_instruction"]["delta_k5_m"]["mean"] > 0  # it reads the instruction
    # the stub reads the instruction as a bag of words: the same words in the other order change nothing
    assert out["reach_two_reverse_two"]["frames"] == 4 and out["reach_two_reverse_two"]["delta_k5_m"]["max"] == 0.0


def test_a_real_policy_sees_images_and_scene_and_a_sceneless_one_has_no_scene_probe():
    demos, meta = frame_set()
    keys = tau0_keys(demos, meta, per_task=1, seed=0)
    torch.manual_seed(0)
    policy, processor = Policy(CFG).eval(), Processor(CFG, NORM)
    out = probe(policy, processor, demos, meta, scenes(), keys, None, seed=0)
    assert out["swap_images"]["delta_k5_m"]["mean"] > 0 and out["swap_scene"]["frames"] == len(keys)
    other = [scenes().warehouses[1 - meta[int(t)].env_id] for t in keys[:, 0]]
    swapped = sample_chunks(policy, processor, demos, keys, None, 0, warehouses=other)
    assert np.abs(swapped - sample_chunks(policy, processor, demos, keys, None, 0)).max() > 0  # the asset tokens
    assert out["reach_two_reverse_two"]["delta_k5_m"]["mean"] > 0  # word positions matter to a transformer
    sceneless = replace(CFG, scene_input="none")
    out = probe(Policy(sceneless).eval(), Processor(sceneless, NORM), demos, meta, scenes(), keys, None, seed=0)
    assert out["swap_scene"] == {"applicable": False}


def test_the_formula_probe_moves_an_stl_aware_chunk_and_needs_two_formulas():
    demos, meta = frame_set()
    keys = tau0_keys(demos, meta, per_task=1, seed=0)
    formulas = ["always[0:10](z >= 0.5)", "eventually[0:20](x <= 3.0)"] * (len(keys) // 2) + [
        "always[0:10](z >= 0.5)"
    ] * (len(keys) % 2)
    aware = replace(CFG, spec_input="graph")
    torch.manual_seed(0)
    policy, processor = Policy(aware).eval(), Processor(aware, NORM)
    out = probe(policy, processor, demos, meta, scenes(), keys, formulas, seed=0)
    assert out["swap_formula"]["frames"] == len(keys) and out["swap_formula"]["delta_k5_m"]["min"] > 0
    # each frame is given the other formula: the probe equals sampling with the formulas exchanged by hand
    other = ["eventually[0:20](x <= 3.0)" if f.startswith("always") else "always[0:10](z >= 0.5)" for f in formulas]
    by_hand = np.linalg.norm(
        sample_chunks(policy, processor, demos, keys, other, 0)
        - sample_chunks(policy, processor, demos, keys, formulas, 0),
        axis=-1,
    )[:, -1]
    assert out["swap_formula"]["delta_k5_m"]["mean"] == pytest.approx(float(by_hand.mean()), abs=1e-4)
    one = probe(policy, processor, demos, meta, scenes(), keys, [formulas[0]] * len(keys), seed=0)
    assert one["swap_formula"] == {"applicable": False}
    assert probe(Blind(), Processor(CFG, NORM), demos, meta, scenes(), keys, None, seed=0)["swap_formula"] == {
        "applicable": False
    }


def test_the_curve_logs_every_snapshot_at_its_step(tmp_path):
    summaries = {
        100: {"all": {"nl_task": 10.0, "collision": 50.0, "first_target_min_dist_m": {"median": 0.5}}},
        200: {
            "all": {"nl_task": 20.0, "collision": None, "first_target_min_dist_m": {"n": 0}},
            "reach": {"nl_task": 30.0},
        },
    }
    loaded = {Path("s/step_0000100.pt"): {"step": 100}, Path("s/step_0000200.pt"): {}}
    tracker, shown = NullTracker(), []
    steps = iter(summaries)
    rows = curve(
        list(loaded),
        lambda p: (None, None, loaded[p]),
        lambda policy, processor: summaries[next(steps)],
        tracker,
        lambda step, s: shown.append(step),
    )
    assert list(rows) == shown == [100, 200]
    assert tracker.metrics == [
        (100, {"all/nl_task": 10.0, "all/collision": 50.0, "all/first_target_min_dist_m_median": 0.5}),
        (200, {"all/nl_task": 20.0, "reach/nl_task": 30.0}),
    ]
    assert snapshot_step(Path("x/step_0001234.pt"), {}) == 1234
    with pytest.raises(ValueError):
        snapshot_step(Path("x/final.pt"), {})
    assert curve_metrics({"all": {"stage_2": None}}) == {}
    table = write_curve_csv(rows, tmp_path / "curve.csv")  # the file `dvc plots show` reads: one row per step
    assert table.read_text().splitlines() == [
        "step,all/nl_task,all/collision,all/first_target_min_dist_m_median,reach/nl_task",
        "100,10,50,0.5,",
        "200,20,,,30",
    ]


def test_a_disabled_tracking_section_gives_the_null_tracker():
    with stage_tracker(
        "diagnose_curve@base", {"method": "base"}, uri="sqlite:///nowhere/x.db", experiment="lvla", enabled=False
    ) as tracker:
        curve([], lambda p: None, lambda *a: {}, tracker)
    assert isinstance(tracker, NullTracker) and tracker.tags["lvla.stage"] == "diagnose_curve@base"
