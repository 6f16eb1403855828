"""Each method's step on the toy data: shared (γ, ε), gradients, and the loss falls."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from lvla.models.policy import Policy
from lvla.models.processor import Processor
from lvla.tracking import NullTracker
from lvla.train.data import bc_samples, sft_samples
from lvla.train.loop import train_loop
from lvla.train.objectives import (
    flow_matching_step,
    ipo_step,
    pair_batch,
    preference_fractions,
    smooth_step,
    trajectory_losses,
)
from tests.defaults import loop_config, objective_config
from tests.train.toy import NORM, config, demonstrations

DEVICE = torch.device("cpu")
PAIRS = np.array([[1, 0, 0], [3, 2, 0], [5, 4, 1]])  # (p+, p-, formula)


def _sft_samples(demos):
    return sft_samples([(t, t % 2, [0, 10, 20]) for t in range(6)], demos)


def test_pairs_share_gamma_and_epsilon_across_windows_and_models():
    demos, cfg = demonstrations(), config()
    # every flight step a candidate (the default profile's logic_vla limits W_i to a 1 m gap)
    s = objective_config(windows=3, pairs_per_step=3, window_gap=None)
    generator = torch.Generator().manual_seed(0)
    batch, a_pos, a_neg, eps, gamma = pair_batch(Processor(cfg, NORM), demos, PAIRS, s, generator, DEVICE)
    assert eps.shape == (9, cfg.chunk, 3) and gamma.shape == (9,)
    for i in range(3):
        block = slice(3 * i, 3 * i + 3)
        assert (eps[block] == eps[3 * i]).all() and (gamma[block] == gamma[3 * i]).all()
    assert not torch.equal(eps[0], eps[3])
    seen = []

    class Recorder(torch.nn.Module):
        def flow_losses(self, batch, chunks, noise, time):
            seen.append((chunks, noise, time))
            return [torch.zeros(noise.shape[0]) for _ in chunks]

    for model in (Recorder(), Recorder()):  # current and reference: one prefix for both actions
        trajectory_losses(model, batch, a_pos, a_neg, eps, gamma, 3, 3)
    assert len(seen) == 2 and all(n is eps and t is gamma for _, n, t in seen)
    assert all(c[0] is a_pos and c[1] is a_neg for c, _, _ in seen)
    # every window's context comes from the satisfying rollout: its frames, its state
    np.testing.assert_array_equal(
        batch["ego"][:3].numpy()[:, 0, 0], demos.ego[[demos.frame_index[(1, s)] for s in (0, 10, 20)], 0, 0]
    )


def test_smooth_term_gradient_reaches_the_policy():
    demos, cfg = demonstrations(), config()
    grads = {}
    for weight in (0.0, 1.0):
        torch.manual_seed(0)
        policy = Policy(cfg)
        s = objective_config(batch_size=4, smooth_weight=weight)
        generator = torch.Generator().manual_seed(1)
        loss, logs, _ = smooth_step(policy, Processor(cfg, NORM), demos, _sft_samples(demos), s, generator, DEVICE)
        loss.backward()
        grads[weight] = policy.action_out.weight.grad.clone()
        assert "smooth_rho" in logs
    assert not torch.allclose(grads[0.0], grads[1.0])  # -ρ̃ moves the action head


def _train(step, policy, steps=60):
    losses = []

    def recording(generator):
        loss, logs, n = step(generator)
        losses.append(loss.item())
        return loss, logs, n

    train_loop(
        policy,
        recording,
        loop_config(steps, lr=3e-3, warmup=2, save_every=10**6, log_every=10),
        NullTracker(),
        0,
        state_path=_tmp_state(),
        fingerprint="x",
        desc="test",
    )
    return np.mean(losses[:5]), np.mean(losses[-5:])


def _tmp_state():
    import tempfile
    from pathlib import Path

    return Path(tempfile.mkdtemp()) / "state.pt"


@pytest.mark.parametrize(
    ("spec", "location"), [("none", "prefix"), ("graph", "prefix"), ("text", "prefix"), ("graph", "action_expert")]
)
def test_flow_matching_methods_lower_their_loss(spec, location):
    demos, cfg = demonstrations(), config(spec_input=spec, spec_location=location)
    torch.manual_seed(0)
    policy = Policy(cfg)
    samples = bc_samples(demos) if spec == "none" else _sft_samples(demos)
    s = objective_config(batch_size=8)
    first, last = _train(
        lambda g: flow_matching_step(policy, Processor(cfg, NORM), demos, samples, s, g, DEVICE), policy
    )
    assert last < 0.7 * first


def test_smooth_method_lowers_its_loss():
    demos, cfg = demonstrations(), config()
    torch.manual_seed(0)
    policy = Policy(cfg)
    s = objective_config(batch_size=8, smooth_weight=0.5)
    first, last = _train(
        lambda g: smooth_step(policy, Processor(cfg, NORM), demos, _sft_samples(demos), s, g, DEVICE), policy
    )
    assert last < first


def test_ipo_lowers_its_loss_and_moves_delta_up():
    demos, cfg = demonstrations(), config()
    torch.manual_seed(0)
    policy = Policy(cfg)
    reference = Policy(cfg)
    reference.load_state_dict(policy.state_dict())
    for p in reference.parameters():
        p.requires_grad_(False)
    s = objective_config(windows=2, pairs_per_step=3, ipo_beta=5.0, ipo_margin=1.0)
    processor = Processor(cfg, NORM)
    before = preference_fractions(policy, reference, processor, demos, PAIRS, s, 7, DEVICE)
    assert before["delta_positive"] == 0.0  # Δ = 0 while the policy is its reference
    first, last = _train(lambda g: ipo_step(policy, reference, processor, demos, PAIRS, s, g, DEVICE), policy, 40)
    assert last < first
    after = preference_fractions(policy, reference, processor, demos, PAIRS, s, 7, DEVICE)
    assert after["delta_positive"] > 0.5 and after["prefers_satisfying"] >= before["prefers_satisfying"]


def test_steps_are_reproducible_from_the_generator():
    demos, cfg = demonstrations(), config(spec_input="none")
    out = []
    for _ in range(2):
        torch.manual_seed(0)
        policy = Policy(cfg)
        generator = torch.Generator().manual_seed(3)
        processor = Processor(cfg, NORM)
        loss, _, _ = flow_matching_step(
            policy, processor, demos, bc_samples(demos), objective_config(), generator, DEVICE
        )
        out.append(loss.item())
    assert out[0] == out[1]


@pytest.mark.parametrize("spec", ["graph", "none"])
def test_spec_dropout_leaves_phi_out_of_a_share_of_the_rows_of_an_stl_aware_policy_only(spec, monkeypatch):
    demos, cfg = demonstrations(), config(spec_input=spec)
    torch.manual_seed(0)
    policy = Policy(cfg)
    seen = []
    real = Policy.forward
    monkeypatch.setattr(Policy, "forward", lambda self, batch, **kw: seen.append(batch) or real(self, batch, **kw))
    samples = bc_samples(demos) if spec == "none" else _sft_samples(demos)
    for p in (0.0, 0.5):
        s = objective_config(batch_size=64, spec_dropout=p)
        flow_matching_step(policy, Processor(cfg, NORM), demos, samples, s, torch.Generator().manual_seed(1), DEVICE)
    plain, dropping = seen
    assert "spec_dropped" not in plain  # off: no draw, the stream of every earlier run is kept
    if spec == "none":  # an STL-blind policy has no φ to leave out, and its stream is kept too
        assert "spec_dropped" not in dropping and torch.equal(dropping["actions"], plain["actions"])
    else:
        assert 0.3 < dropping["spec_dropped"].float().mean() < 0.7


def test_a_displaced_observation_is_taught_the_way_back_to_the_demonstration():
    from lvla.train.objectives import _batch

    demos, cfg = demonstrations(), config(scene_input="assets", spec_input="none")
    processor = Processor(cfg, NORM)
    traj, steps, shift = np.array([1, 2]), np.array([10, 0]), np.array([[0.1, -0.2, 0.05], [0.0, 0.0, 0.0]])
    plain = _batch(processor, demos, traj, steps, None, DEVICE)
    moved = _batch(processor, demos, traj, steps, None, DEVICE, shift)
    # the targets are the same absolute positions, so the offsets from the displaced position change by -shift
    std = torch.tensor(NORM.action_std, dtype=torch.float32)
    delta = (moved["actions"] - plain["actions"]) * std
    torch.testing.assert_close(delta, torch.tensor(-shift, dtype=torch.float32)[:, None].expand_as(delta))
    assert not torch.equal(moved["state"][0], plain["state"][0]) and torch.equal(moved["state"][1], plain["state"][1])
    assert not torch.equal(moved["scene_boxes"][0], plain["scene_boxes"][0])  # the assets seen from there
    assert torch.equal(moved["ego"], plain["ego"])  # the frames stay as rendered


def _window_steps(processor, demos, chunk, label, context):
    """The flight steps of ``context`` at which ``chunk`` is ``label``'s positions as offsets from p_τ(context)."""
    out = set()
    for step in demos.flight_steps_of(context):
        target = processor.normalizer.actions(demos.chunk_at(label, step)[None], demos.position_at(context, step)[None])
        if torch.allclose(chunk[None], target):
            out.add(step)
    return out


def test_reversed_windows_judge_both_chunks_in_the_violating_rollouts_context():
    demos, cfg = demonstrations(), config()
    processor = Processor(cfg, NORM)
    s = objective_config(windows=2, reversed_windows=1, pairs_per_step=3, window_gap=None)
    assert s.windows_per_pair == 3
    batch, a_pos, a_neg, eps, gamma = pair_batch(processor, demos, PAIRS, s, torch.Generator().manual_seed(0), DEVICE)
    assert a_pos.shape[0] == a_neg.shape[0] == eps.shape[0] == gamma.shape[0] == 9
    assert (eps[:3] == eps[0]).all() and (gamma[:3] == gamma[0]).all()  # one (γ, ε) per pair, reversed window too
    # pair (1 ≻ 0): windows 0 and 1 in o⁺ (rollout 1's own chunk), window 2 in o⁻ (rollout 0's own chunk)
    for w in (0, 1):
        assert _window_steps(processor, demos, a_pos[w], 1, 1) & _window_steps(processor, demos, a_neg[w], 0, 1)
    steps = _window_steps(processor, demos, a_neg[2], 0, 0) & _window_steps(processor, demos, a_pos[2], 1, 0)
    assert steps
    frames = demos.ego[[demos.frame_index[(0, st)] for st in steps]]
    assert any(np.array_equal(batch["ego"][2].numpy(), f) for f in frames)  # o⁻'s own frame


def test_without_reversed_windows_every_window_is_judged_in_the_satisfying_context():
    demos, cfg = demonstrations(), config()
    processor = Processor(cfg, NORM)
    s = objective_config(windows=2, pairs_per_step=3, window_gap=None)
    assert s.reversed_windows == 0 and s.windows_per_pair == 2
    _, a_pos, a_neg, _, _ = pair_batch(processor, demos, PAIRS, s, torch.Generator().manual_seed(0), DEVICE)
    for w, (pos, neg, _) in enumerate(np.repeat(PAIRS, 2, axis=0)):
        own = _window_steps(processor, demos, a_pos[w], pos, pos)
        assert own & _window_steps(processor, demos, a_neg[w], neg, pos)


def test_a_reversed_gap_keeps_the_reversed_windows_where_the_two_rollouts_fly_close():
    demos, cfg = demonstrations(), config()
    processor = Processor(cfg, NORM)
    pair = PAIRS[:1]  # (1 ≻ 0)
    gaps = {
        st: float(np.linalg.norm(demos.position_at(1, st) - demos.position_at(0, st)))
        for st in demos.flight_steps_of(0)
    }
    limit = float(np.median(list(gaps.values())))
    assert min(gaps.values()) < limit < max(gaps.values())  # the toy pair both nears and parts
    s = objective_config(windows=1, reversed_windows=8, pairs_per_step=1, window_gap=None, reversed_gap=limit)
    _, a_pos, a_neg, _, _ = pair_batch(processor, demos, pair, s, torch.Generator().manual_seed(0), DEVICE)
    for w in range(1, 9):  # window 0 in o⁺ (no gap there), windows 1.. 8 in o⁻
        steps = _window_steps(processor, demos, a_neg[w], 0, 0) & _window_steps(processor, demos, a_pos[w], 1, 0)
        assert steps and all(gaps[st] <= limit for st in steps)
    # without it the reversed windows take window_gap's candidates (here every flight step)
    assert objective_config(reversed_windows=1).reversed_gap is None


def test_the_flight_term_adds_flow_matching_on_the_satisfying_rollouts_to_stage_2(monkeypatch):
    from lvla.train import objectives

    demos, cfg = demonstrations(), config()
    torch.manual_seed(0)
    policy = Policy(cfg)
    reference = Policy(cfg)
    reference.load_state_dict(policy.state_dict())
    processor = Processor(cfg, NORM)
    plain = objective_config(windows=2, pairs_per_step=3)
    with_flight = objective_config(windows=2, pairs_per_step=3, flight_weight=0.5)
    a, logs_a, n_a = ipo_step(
        policy, reference, processor, demos, PAIRS, plain, torch.Generator().manual_seed(4), DEVICE
    )
    g = torch.Generator().manual_seed(4)
    b, logs_b, n_b = ipo_step(policy, reference, processor, demos, PAIRS, with_flight, g, DEVICE)
    assert "flight_loss" not in logs_a and logs_b["flight_loss"] > 0 and n_b == n_a * 3 // 2
    # the IPO part draws the same pairs, windows and noise first; the flight term comes on top, weighted
    torch.testing.assert_close(b, a + 0.5 * torch.tensor(logs_b["flight_loss"]))
    assert logs_b["ipo"] == logs_a["ipo"]
    # the flight term's contexts are the satisfying rollouts' own flight steps, labelled with their own chunks
    seen = []

    def recording(processor, demos, traj, steps, formulas, device, shift=None, labels=None):
        seen.append((traj.tolist(), steps.tolist(), formulas, labels))
        return real(processor, demos, traj, steps, formulas, device, shift, labels)

    real = objectives._batch
    monkeypatch.setattr(objectives, "_batch", recording)
    fm = objectives.flight_loss(policy, processor, demos, PAIRS, with_flight, torch.Generator().manual_seed(0), DEVICE)
    assert fm.ndim == 0 and fm.requires_grad
    ((traj, steps, formulas, labels),) = seen
    assert traj == [1, 1, 3, 3, 5, 5] and labels is None
    assert all(st in demos.flight_steps_of(t) for t, st in zip(traj, steps, strict=True))
    assert formulas == [demos.formulas[f] for f in (0, 0, 0, 0, 1, 1)]


SWAP_PAIRS = np.array([[1, 0, 0], [0, 1, 1], [3, 2, 0], [3, 1, 1]])  # 0 violates φ0, 1 violates φ1, 2 violates φ0


def test_swapped_formulas_draw_one_of_each_rollouts_formulas():
    from lvla.train.data import violated_formulas
    from lvla.train.objectives import swapped_formulas

    violated = violated_formulas(SWAP_PAIRS)
    # p⁺ 1 violates φ1, p⁺ 0 violates φ0, p⁺ 3 violates nothing in P
    assert swapped_formulas(SWAP_PAIRS[:, 0], violated, torch.Generator().manual_seed(0)) == [1, 0, None, None]
    drawn = {
        swapped_formulas(np.array([5]), {5: np.array([2, 7])}, torch.Generator().manual_seed(i))[0] for i in range(20)
    }
    assert drawn == {2, 7}


def _swap_terms(swapped, weight=1.0):
    from lvla.train.objectives import formula_swap_loss, pair_rows

    demos, cfg = demonstrations(), config()
    torch.manual_seed(0)
    policy, reference = Policy(cfg), Policy(cfg)
    reference.load_state_dict(policy.state_dict())
    processor = Processor(cfg, NORM)
    s = objective_config(windows=2, pairs_per_step=4, window_gap=None, formula_weight=weight)
    g = torch.Generator().manual_seed(0)
    rows = pair_rows(demos, SWAP_PAIRS, s, g)
    batch, a_pos, a_neg, eps, gamma = pair_batch(processor, demos, SWAP_PAIRS, s, g, DEVICE, rows)
    cur_pos, _ = trajectory_losses(policy, batch, a_pos, a_neg, eps, gamma, 4, 2)
    with torch.no_grad():
        ref_pos, _ = trajectory_losses(reference, batch, a_pos, a_neg, eps, gamma, 4, 2)
    loss = formula_swap_loss(
        policy, reference, processor, demos, rows, batch, swapped, a_pos, eps, gamma, cur_pos, ref_pos, s, DEVICE
    )
    loss.backward()
    grads = [p.grad for p in policy.parameters() if p.grad is not None]
    return loss, grads


def test_the_formula_swap_term_starts_at_the_huber_of_minus_the_margin():
    # policy == reference: q under φ and under φ̃ are both 0, Δ = 0, H_1(0 − 1) = ½ per kept pair
    loss, grads = _swap_terms([1, 0, None, None])
    assert float(loss) == pytest.approx(0.5)
    assert max(float(g.abs().max()) for g in grads) > 1e-3


def test_only_the_formula_can_make_the_swap_margin():
    # with φ̃ = φ (each pair's own formula) the two losses are the same number up to rounding (two prefix passes):
    # the gradient vanishes, where a real φ̃ gives one of order 0.01-0.1
    loss, grads = _swap_terms([0, 1, 0, 1])
    assert float(loss) == pytest.approx(0.5)
    assert max(float(g.abs().max()) for g in grads) < 1e-6


def test_without_a_violated_formula_the_swap_term_is_zero():
    loss, grads = _swap_terms([None, None, None, None])
    assert float(loss) == 0.0 and all(float(g.abs().sum()) == 0 for g in grads)


def test_the_formula_swap_term_comes_on_top_of_stage_2():
    from lvla.train.data import violated_formulas

    demos, cfg = demonstrations(), config()
    torch.manual_seed(0)
    policy, reference = Policy(cfg), Policy(cfg)
    reference.load_state_dict(policy.state_dict())
    processor = Processor(cfg, NORM)
    plain = objective_config(windows=2, pairs_per_step=3)
    swap = objective_config(windows=2, pairs_per_step=3, formula_weight=0.5)
    violated = violated_formulas(SWAP_PAIRS)
    a, logs_a, n_a = ipo_step(
        policy, reference, processor, demos, SWAP_PAIRS, plain, torch.Generator().manual_seed(4), DEVICE
    )
    b, logs_b, n_b = ipo_step(
        policy, reference, processor, demos, SWAP_PAIRS, swap, torch.Generator().manual_seed(4), DEVICE, violated
    )
    assert "formula_swap" not in logs_a and logs_b["ipo"] == logs_a["ipo"] and n_b == n_a * 3 // 2
    torch.testing.assert_close(b, a + 0.5 * torch.tensor(logs_b["formula_swap"]))


def _swap_step(swaps, weight=1.0, margin=0.02):
    demos, cfg = demonstrations(), config()
    torch.manual_seed(0)
    policy = Policy(cfg)
    s = objective_config(batch_size=6, swap_weight=weight, swap_margin=margin)
    samples = _sft_samples(demos)
    loss, logs, n = flow_matching_step(
        policy, Processor(cfg, NORM), demos, samples, s, torch.Generator().manual_seed(3), DEVICE, swaps
    )
    return policy, loss, logs, n


def test_the_swap_margin_adds_the_hinge_of_the_margin_to_flow_matching():
    # at initialisation φ barely moves the loss, so each kept row's hinge is m − (ℓ(φ̃) − ℓ(φ)) ≈ m
    swaps = {t: np.array([1 - t % 2]) for t in range(6)}  # every rollout fails the other formula
    _, loss, logs, n = _swap_step(swaps)
    assert n == 12 and logs["swap_margin"] == pytest.approx(0.02, abs=0.01)
    assert float(loss) == pytest.approx(logs["flow_matching_loss"] + logs["swap_margin"], rel=1e-5)


def test_the_swap_margin_is_zero_without_a_failed_formula_and_flow_matching_unchanged():
    _, loss, logs, _ = _swap_step({})
    assert logs["swap_margin"] == 0.0 and float(loss) == pytest.approx(logs["flow_matching_loss"])


def test_a_zero_margin_asks_nothing_once_phi_already_separates():
    swaps = {t: np.array([1 - t % 2]) for t in range(6)}
    _, _, logs, _ = _swap_step(swaps, margin=0.0)
    assert logs["swap_margin"] >= 0.0  # a hinge: never negative, and with m = 0 only a reversed φ costs anything
