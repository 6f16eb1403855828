"""`lvla bench profile` on a small model: FLOPs add up, labels come off again (no timing asserted)."""

from __future__ import annotations

import numpy as np
import torch

from lvla.bench.policy import _batch
from lvla.bench.profile import PARTS, _labelled, profile_step, report, step_flops
from lvla.models.policy import Policy
from tests.bench.small import small_config
from tests.sim.scenes import one_box


def test_the_parts_flops_add_up_to_the_step():
    policy = Policy(small_config())
    flops = step_flops(policy, _batch(policy.cfg, one_box(), 2, np.random.default_rng(0)))
    for direction in ("forward", "backward"):
        parts = sum(flops[p][direction] for p in (*PARTS, "other"))
        assert abs(parts - flops["total"][direction]) <= 1e-6 * flops["total"][direction]
    assert flops["prefix"]["forward"] > 0 and flops["expert"]["forward"] > 0 and flops["vision"]["forward"] > 0
    assert flops["total"]["backward"] > flops["total"]["forward"]  # two matmuls back for each forward one
    assert all(p.grad is None for p in policy.parameters())  # the counting step leaves no gradient behind


def test_the_labels_come_off_and_the_outputs_are_unchanged():
    policy = Policy(small_config())
    batch = _batch(policy.cfg, one_box(), 2, np.random.default_rng(0))
    noise, time = torch.randn_like(batch["actions"]), torch.full((2,), 0.3)
    before = policy(batch, noise=noise, time=time)[0]
    with _labelled(policy):
        assert "forward" in vars(policy.vision) and "prefix_step" in vars(policy.layers[0])
        during = policy(batch, noise=noise, time=time)[0]
    assert "forward" not in vars(policy.vision) and "prefix_step" not in vars(policy.layers[0])
    assert torch.equal(before, during)


def test_the_report_names_every_part_and_phase():
    cfg = small_config()
    result = profile_step(cfg, one_box(), batch_size=2, steps=1)
    assert set(PARTS) <= set(result["times"]) and {"data", "backward", "optimizer"} <= set(result["times"])
    text = report(cfg, result)
    for row in ("vision forward", "prefix forward", "expert forward", "prefix backward", "clip + AdamW + EMA"):
        assert row in text
    assert "GFLOP per sample" in text and "fp32 matmul" in text
