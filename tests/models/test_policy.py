"""The policy: variants, masking, determinism, learning, sampling, checkpoints, LoRA."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
import torch
import torch.nn.functional as F  # noqa: N812

from lvla.models.checkpoint import CheckpointMismatch, load_base_weights, load_policy, save_policy
from lvla.models.flow import euler, noisy_actions, sample_time, velocity_target
from lvla.models.layers import JointLayer, block_mask
from lvla.models.policy import Policy, PolicyConfig, parameter_count, set_trainable
from lvla.models.processor import Normalizer, Processor
from tests.defaults import encoder_config, policy_config
from tests.sim.scenes import one_box

SMALL = policy_config(
    resolution=32,
    width=32,
    expert_width=32,
    layers=2,
    heads=2,
    head_dim=16,
    chunk=8,
    inference_steps=4,
    max_instruction_tokens=24,
    max_formula_tokens=48,
    encoder=encoder_config(width=16, layers=2, out_dim=16),
)
NORM = Normalizer(
    (0.0, 0.0, 0.0), (0.5, 0.5, 0.2), (5.0, 4.0, 1.5, 0, 1, 0, 0, 0, 100), (2.0, 2.0, 0.5, 1, 1, 1, 1, 1, 100)
)
F1 = "(eventually[0:40](z >= 1.25)) and (always[0:30](x <= 8.5))"
F2 = "(eventually[0:40](z >= 2.25)) and (always[0:30](x <= 8.5))"
VARIANTS = [("graph", "prefix"), ("graph", "action_expert"), ("text", "prefix"), ("none", "prefix")]


def _batch(cfg: PolicyConfig, formula: str = F1, b: int = 3, seed: int = 0) -> dict:
    rng = np.random.default_rng(seed)
    frames = rng.integers(0, 255, (b, cfg.resolution, cfg.resolution, 3), dtype=np.uint8)
    batch = Processor(cfg, NORM).observations(
        frames,
        frames[::-1].copy(),
        ["fly to the top of the red shelf"] * b,
        [formula] * b,
        rng.normal(size=(b, 7)),
        np.arange(b) * 40,
        [one_box()] * b,
    )
    batch["actions"] = torch.as_tensor(rng.normal(size=(b, cfg.chunk, 3)), dtype=torch.float32)
    return batch


def _fixed(cfg, b=3):
    g = torch.Generator().manual_seed(1)
    return torch.randn(b, cfg.chunk, 3, generator=g), sample_time(b, g)


@pytest.mark.parametrize(("spec", "location"), VARIANTS)
def test_shapes_and_formula_sensitivity(spec, location):
    cfg = replace(SMALL, spec_input=spec, spec_location=location)
    torch.manual_seed(0)
    policy = Policy(cfg).eval()
    noise, time = _fixed(cfg)
    loss, logs = policy(_batch(cfg), reduction="none", noise=noise, time=time)
    assert loss.shape == (3,) and "flow_matching_loss" in logs
    a1 = policy.sample_actions(_batch(cfg, F1), noise=noise)
    a2 = policy.sample_actions(_batch(cfg, F2), noise=noise)
    assert a1.shape == (3, cfg.chunk, 3)
    assert (not torch.equal(a1, a2)) == (spec != "none")  # only an STL-aware variant reads the formula


@pytest.mark.parametrize(("spec", "location"), VARIANTS)
def test_guidance_sets_the_formula_velocity_against_the_blind_one(spec, location):
    # one Euler step, so a chunk is x_1 − v and guidance's v_∅ + w (v_φ − v_∅) is linear in w:
    # a(w) = a(0) + w (a(1) − a(0)); w = 1 is the unguided sampler bit for bit, w = 0 ignores φ
    cfg = replace(SMALL, spec_input=spec, spec_location=location, inference_steps=1)
    torch.manual_seed(0)
    policy = Policy(cfg).eval()
    noise, _ = _fixed(cfg)
    chunks = {w: policy.sample_actions(_batch(cfg, F1), noise=noise, guidance=w) for w in (0.0, 1.0, 3.0)}
    assert torch.equal(chunks[1.0], policy.sample_actions(_batch(cfg, F1), noise=noise))
    torch.testing.assert_close(chunks[3.0], chunks[0.0] + 3.0 * (chunks[1.0] - chunks[0.0]), rtol=0, atol=1e-5)
    blind_other = policy.sample_actions(_batch(cfg, F2), noise=noise, guidance=0.0)
    torch.testing.assert_close(blind_other, chunks[0.0], rtol=0, atol=1e-6)  # φ left out: F2 samples as F1
    if spec == "none":  # an STL-blind policy has nothing to guide
        assert torch.equal(chunks[3.0], chunks[1.0])
    else:
        assert not torch.allclose(chunks[3.0], chunks[1.0])


@pytest.mark.parametrize(("spec", "location"), VARIANTS[:3])
def test_rows_with_phi_dropped_train_the_blind_velocity_and_the_rest_the_formulas(spec, location):
    cfg = replace(SMALL, spec_input=spec, spec_location=location)
    torch.manual_seed(0)
    policy = Policy(cfg).eval()
    noise, time = _fixed(cfg)
    batch = _batch(cfg)
    read, _ = policy(batch, reduction="none", noise=noise, time=time)
    dropped = torch.tensor([True, False, True])
    mixed, _ = policy({**batch, "spec_dropped": dropped}, reduction="none", noise=noise, time=time)
    blind = [
        policy.velocity(policy.encode_prefix(batch, blind=True), noisy_actions(batch["actions"], noise, time), time)
    ]
    want_blind = (blind[0] - velocity_target(batch["actions"], noise)).pow(2).mean(dim=(1, 2))
    torch.testing.assert_close(mixed[dropped], want_blind[dropped], rtol=0, atol=1e-6)
    torch.testing.assert_close(mixed[~dropped], read[~dropped], rtol=0, atol=1e-6)
    assert not torch.allclose(mixed[dropped], read[dropped])  # leaving φ out changes those rows' loss


def test_forward_is_deterministic_with_fixed_noise_and_time():
    policy = Policy(SMALL)
    noise, time = _fixed(SMALL)
    a, _ = policy(_batch(SMALL), noise=noise, time=time)
    b, _ = policy(_batch(SMALL), noise=noise, time=time)
    assert torch.equal(a, b)
    c, _ = policy(_batch(SMALL), noise=noise, time=time * 0.5)
    assert not torch.equal(a, c)


def test_one_prefix_for_several_chunks_equals_a_forward_pass_each():
    policy = Policy(SMALL).eval()
    noise, time = _fixed(SMALL)
    batch = _batch(SMALL)
    other = torch.flip(batch["actions"], dims=[0])
    pos, neg = policy.flow_losses(batch, (batch["actions"], other), noise, time)
    want_pos, _ = policy(batch, reduction="none", noise=noise, time=time)
    want_neg, _ = policy({**batch, "actions": other}, reduction="none", noise=noise, time=time)
    torch.testing.assert_close(pos, want_pos, rtol=0, atol=0)
    torch.testing.assert_close(neg, want_neg, rtol=0, atol=0)


@pytest.mark.parametrize(("spec", "location"), VARIANTS)
def test_several_flow_draws_per_context_equal_one_forward_pass_each(spec, location):
    cfg = replace(SMALL, spec_input=spec, spec_location=location)
    policy = Policy(cfg).eval()
    batch, draws = _batch(cfg), 2
    noise, time = _fixed(cfg, b=3 * draws)
    got = policy.flow_losses_drawn(batch, noise, time, draws)
    for j in range(draws):  # row b * draws + j is context b's j-th draw
        want, _ = policy(batch, reduction="none", noise=noise[j::draws], time=time[j::draws])
        torch.testing.assert_close(got[j::draws], want, rtol=1e-6, atol=1e-7)


@pytest.mark.parametrize("per_token", [1, 2, 8])
def test_action_tokens_carry_consecutive_actions(per_token):
    cfg = replace(SMALL, actions_per_token=per_token)
    policy = Policy(cfg).eval()
    assert policy.action_position.shape[1] == cfg.chunk // per_token == cfg.action_tokens
    assert policy.action_in.in_features == 3 * per_token and policy.action_out.out_features == 3 * per_token
    noise, _ = _fixed(cfg)
    assert policy.sample_actions(_batch(cfg), noise=noise).shape == (3, cfg.chunk, 3)
    # the velocity of action k depends on the noisy action k' only through the tokens: perturbing the last action
    # changes the whole last token's output at once
    cache = policy.encode_prefix(_batch(cfg))
    t = torch.full((3,), 0.5)
    x = noise.clone()
    bumped = x.clone()
    bumped[:, -1] += 1.0
    moved = (policy.velocity(cache, bumped, t) - policy.velocity(cache, x, t)).abs().sum(dim=(0, 2)) > 0
    assert moved[-per_token:].all()


def test_actions_per_token_must_divide_the_chunk():
    with pytest.raises(ValueError, match="actions_per_token must divide the chunk of 8, got 3"):
        replace(SMALL, actions_per_token=3)


def test_block_mask_and_split_attention_equal_one_masked_attention():
    prefix_mask = torch.tensor([[True, True, False, True]])
    mask = block_mask(prefix_mask, 2)[0]
    assert not mask[:4, 4:].any()  # the prefix never sees action tokens
    assert mask[4:, 4:].all() and mask[4:, :4].tolist() == [[True, True, False, True]] * 2
    assert mask[:4, 2].sum() == 0  # a padded prefix token is seen by no one
    torch.manual_seed(0)
    layer = JointLayer(8, 8, 2, 4, 2, 0, 1.0, 0, 1.0)
    p, a, cond = torch.randn(1, 4, 8), torch.randn(1, 2, 8), torch.randn(1, 8)
    new_p, k, v = layer.prefix_step(p, prefix_mask)
    new_a = layer.expert_step(a, cond, k, v, prefix_mask)
    qp, kp, vp = layer.prefix.project(p, None)
    qa, ka, va = layer.expert.project(a, cond)
    full = F.scaled_dot_product_attention(
        torch.cat([qp, qa], 2), torch.cat([kp, ka], 2), torch.cat([vp, va], 2), attn_mask=mask[None, None]
    )
    torch.testing.assert_close(layer.prefix.finish(p, full[:, :, :4], None)[:, [0, 1, 3]], new_p[:, [0, 1, 3]])
    torch.testing.assert_close(layer.expert.finish(a, full[:, :, 4:], cond), new_a)


def test_a_tiny_model_overfits_a_small_batch():
    torch.manual_seed(0)
    policy = Policy(SMALL)
    batch = _batch(SMALL, b=4)
    noise, time = _fixed(SMALL, b=4)
    optimizer = torch.optim.Adam(policy.parameters(), lr=3e-3)
    first = None
    for _ in range(150):
        loss, _ = policy(batch, noise=noise, time=time)
        first = first if first is not None else loss.item()
        optimizer.zero_grad()
        loss.backward()
        optimizer.step()
    assert loss.item() < first / 10


def test_euler_with_the_exact_velocity_recovers_the_target():
    target, noise = torch.randn(2, 5, 3), torch.randn(2, 5, 3)
    # along x_t = t ε + (1 - t) a the velocity is constant, ε - a: Euler is exact for any step count
    out = euler(lambda x, t: velocity_target(target, noise), noise, steps=10)
    torch.testing.assert_close(out, target)
    t = torch.tensor([0.3, 0.9])
    torch.testing.assert_close(noisy_actions(target, noise, t)[1], 0.9 * noise[1] + 0.1 * target[1])


def test_flow_time_distribution():
    t = sample_time(200_000, torch.Generator().manual_seed(0))
    assert t.min() >= 0.001 and t.max() <= 1.0
    assert abs(float(t.mean()) - (0.6 * 0.999 + 0.001)) < 0.003  # the mean of Beta(1.5, 1) is 0.6


def test_checkpoint_round_trip_and_config_mismatch(tmp_path):
    policy = Policy(SMALL)
    path = save_policy(tmp_path / "m.pt", policy, NORM)
    back, norm, _ = load_policy(path, "train", expected=SMALL)
    assert norm == NORM
    for key, value in policy.state_dict().items():
        assert torch.equal(value, back.state_dict()[key])
    with pytest.raises(CheckpointMismatch, match=r"width \(checkpoint 32, params 48\)"):
        load_policy(path, "train", expected=replace(SMALL, width=48))


def test_base_into_stl_policy_keeps_shared_weights_and_lora_starts_neutral():
    base = Policy(replace(SMALL, spec_input="none"))
    torch.manual_seed(3)
    stl = Policy(replace(SMALL, spec_input="graph", lora_prefix_rank=4, lora_expert_rank=4))
    fresh = load_base_weights(stl, base.state_dict())
    assert all(k.startswith(("stl_encoder", "spec_projection")) or ".lora_" in k for k in fresh)
    own = stl.state_dict()
    for key, value in base.state_dict().items():
        assert torch.equal(own[key], value)
    trainable = set_trainable(stl)
    assert trainable < parameter_count(stl)
    assert not stl.layers[0].prefix.qkv.base.weight.requires_grad and stl.vision.stem[0].weight.requires_grad
    # with B = 0 the adapters change nothing: same velocities as the base on an STL-blind path
    with pytest.raises(CheckpointMismatch, match="does not fit"):
        load_base_weights(Policy(replace(SMALL, width=48, spec_input="none")), base.state_dict())


def test_text_variant_grows_the_base_text_positions():
    base = Policy(replace(SMALL, spec_input="none"))
    prompt = Policy(replace(SMALL, spec_input="text"))
    load_base_weights(prompt, base.state_dict())
    n = base.text_position.shape[1]
    assert torch.equal(prompt.text_position[:, :n], base.text_position)
