"""Initialisation of each method from its parent, and the resumable loop."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from lvla.errors import ArtifactError
from lvla.models.checkpoint import save_policy
from lvla.models.encoder_checkpoint import save_encoder
from lvla.models.policy import Policy
from lvla.models.processor import Processor
from lvla.tracking import NullTracker
from lvla.train.data import bc_samples
from lvla.train.loop import fingerprint, lr_factor, train_loop
from lvla.train.methods import build_policy, method_policy_config
from lvla.train.objectives import flow_matching_step
from tests.defaults import loop_config, method, objective_config
from tests.train.toy import NORM, config, demonstrations

SFT = method("stl_sft", steps=3)
LOGIC = method("logic_vla", steps=3)


def test_base_into_stl_sft_keeps_every_shared_weight_and_loads_the_encoder(tmp_path):
    torch.manual_seed(0)
    base = Policy(config(spec_input="none"))
    save_policy(tmp_path / "base.pt", base, NORM, extra={"method": {"name": "base"}})
    cfg = method_policy_config(SFT, config())
    encoder_src = Policy(cfg).stl_encoder
    save_encoder(encoder_src, cfg.encoder, ("x", "y", "z"), tmp_path / "stl_encoder.pt")
    policy, normalizer, reference = build_policy(SFT, cfg, tmp_path / "base.pt", tmp_path / "stl_encoder.pt", seed=5)
    assert normalizer == NORM and reference is None
    own = policy.state_dict()
    for key, value in base.state_dict().items():
        assert torch.equal(own[key], value), key
    for key, value in encoder_src.state_dict().items():
        assert torch.equal(own[f"stl_encoder.{key}"], value)


def test_a_zero_spec_projection_gives_every_seed_the_same_constant_spec_tokens(tmp_path):
    torch.manual_seed(0)
    save_policy(tmp_path / "base.pt", Policy(config(spec_input="none")), NORM, extra={"method": {"name": "base"}})
    cfg = method_policy_config(SFT, config())
    save_encoder(Policy(cfg).stl_encoder, cfg.encoder, ("x", "y", "z"), tmp_path / "stl_encoder.pt")

    def build(seed, zero):
        return build_policy(SFT, cfg, tmp_path / "base.pt", tmp_path / "stl_encoder.pt", seed, zero)[0]

    zeros = [build(seed, True).spec_projection for seed in (1, 2)]
    assert all(not p.weight.any() and not p.bias.any() for p in zeros)
    assert not torch.equal(build(1, False).spec_projection.weight, build(2, False).spec_projection.weight)


def test_the_base_second_phase_continues_its_first_with_its_normaliser(tmp_path):
    second = method("base", steps=3)
    assert second.init == "base_scratch"
    cfg = method_policy_config(second, config(spec_input="none"))
    first = Policy(cfg)
    save_policy(tmp_path / "base_scratch.pt", first, NORM, extra={"method": {"name": "base_scratch"}})
    policy, normalizer, reference = build_policy(second, cfg, tmp_path / "base_scratch.pt", None, seed=2)
    assert normalizer == NORM and reference is None
    assert all(torch.equal(policy.state_dict()[k], v) for k, v in first.state_dict().items())
    lora = config(spec_input="none", lora_prefix_rank=4, lora_expert_rank=4)
    for phase in (second, method("base_scratch")):  # both phases train every weight, as the paper's base
        cfg = method_policy_config(phase, lora)
        assert cfg.lora_prefix_rank == 0 == cfg.lora_expert_rank
    assert method_policy_config(SFT, lora).lora_prefix_rank == 4


def test_stage_two_starts_from_its_parent_with_a_frozen_copy(tmp_path):
    cfg = method_policy_config(LOGIC, config())
    parent = Policy(cfg)
    save_policy(tmp_path / "stl_sft.pt", parent, NORM, extra={"method": {"name": "stl_sft"}})
    policy, _, reference = build_policy(LOGIC, cfg, tmp_path / "stl_sft.pt", None, seed=1)
    for key, value in parent.state_dict().items():
        assert torch.equal(policy.state_dict()[key], value) and torch.equal(reference.state_dict()[key], value)
    assert not any(p.requires_grad for p in reference.parameters())
    with pytest.raises(ValueError, match="same config"):
        build_policy(LOGIC, method_policy_config(LOGIC, config(n_spec=2)), tmp_path / "stl_sft.pt", None, seed=1)


def test_an_init_checkpoint_of_another_method_is_refused(tmp_path):
    cfg = method_policy_config(LOGIC, config())
    save_policy(tmp_path / "other.pt", Policy(cfg), NORM, extra={"method": {"name": "prompt_sft"}})
    with pytest.raises(ArtifactError, match="checkpoint of 'prompt_sft', not of 'stl_sft'"):
        build_policy(LOGIC, cfg, tmp_path / "other.pt", None, seed=1)


def test_lr_schedule():
    s = loop_config(100, warmup=10)
    assert lr_factor(0, s) == pytest.approx(0.1) and lr_factor(9, s) == pytest.approx(1.0)
    assert lr_factor(99, s) == pytest.approx(0.1, abs=0.01) and lr_factor(50, s) < lr_factor(20, s)


def _run(tmp_path, steps, crash_at=None):
    demos, cfg = demonstrations(), config(spec_input="none")
    torch.manual_seed(0)
    policy = Policy(cfg)
    processor, samples, s = Processor(cfg, NORM), bc_samples(demos), objective_config(batch_size=4)
    count = {"n": 0}

    def step(generator):
        count["n"] += 1
        if crash_at is not None and count["n"] == crash_at:
            raise KeyboardInterrupt("killed")
        return flow_matching_step(policy, processor, demos, samples, s, generator, torch.device("cpu"))

    settings = loop_config(steps, lr=1e-3, warmup=2, save_every=3, log_every=1)
    trained = train_loop(policy, step, settings, NullTracker(), 0, tmp_path / "state.pt", "fp", "t")
    return policy, trained


def test_a_killed_run_resumes_and_ends_where_an_uninterrupted_one_does(tmp_path):
    straight, straight_run = _run(tmp_path / "a", 8)
    with pytest.raises(KeyboardInterrupt):
        _run(tmp_path / "b", 8, crash_at=5)  # killed after the state at step 3 was saved
    assert (tmp_path / "b" / "state.pt").is_file()
    resumed, resumed_run = _run(tmp_path / "b", 8)
    assert not (tmp_path / "b" / "state.pt").exists()
    for key, value in straight.state_dict().items():
        assert torch.equal(resumed.state_dict()[key], value), key
    # the learning curve survives the kill: every step logged once, in order, as in the uninterrupted run
    assert [row["step"] for row in resumed_run.history] == list(range(1, 9))
    assert resumed_run.history == straight_run.history
    assert "samples_per_s" not in resumed_run.history[0] and resumed_run.last["loss"] == resumed_run.history[-1]["loss"]


def test_a_state_from_other_inputs_is_ignored(tmp_path, capsys):
    with pytest.raises(KeyboardInterrupt):
        _run(tmp_path, 8, crash_at=5)
    demos, cfg = demonstrations(), config(spec_input="none")
    policy = Policy(cfg)
    processor, samples = Processor(cfg, NORM), bc_samples(demos)
    calls = []

    def step(generator):
        calls.append(1)
        return flow_matching_step(
            policy, processor, demos, samples, objective_config(batch_size=4), generator, torch.device("cpu")
        )

    train_loop(policy, step, loop_config(4, warmup=1), NullTracker(), 0, tmp_path / "state.pt", "other", "t")
    assert len(calls) == 4 and "starting over" in capsys.readouterr().err
    assert np.isfinite(sum(p.sum().item() for p in policy.parameters()))


def test_the_fingerprint_covers_params_init_and_source_code(tmp_path):
    a, b = tmp_path / "a.py", tmp_path / "b.py"
    a.write_text("x = 1\n"), b.write_text("y = 2\n")
    base = fingerprint({"lr": 1e-3}, None, [a, b])
    assert fingerprint({"lr": 1e-3}, None, [b, a]) == base  # the order the modules were imported in does not count
    moved = tmp_path / "copy"
    moved.mkdir()
    (moved / "a.py").write_text("x = 1\n"), (moved / "b.py").write_text("y = 2\n")
    assert fingerprint({"lr": 1e-3}, None, [moved / "a.py", moved / "b.py"]) == base  # nor where the checkout is
    assert fingerprint({"lr": 2e-3}, None, [a, b]) != base
    b.write_text("y = 3\n")
    assert fingerprint({"lr": 1e-3}, None, [a, b]) != base
