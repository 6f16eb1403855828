"""Twelfth sitting: is Stage 2's loss of the NL task the direction IPO moves the weights, or any move that large?

usage: perturb.py STL_SFT.pt LOGIC_VLA.pt OUT.pt MODE SCALE SEED

d_t = θ_logic − θ_sft per weight tensor t. OUT holds θ_sft + SCALE · r_t with
  MODE ipo:     r_t = d_t (SCALE 1 is Logic-VLA itself; 0.5 half of Stage 2's move),
  MODE gauss:   r_t a Gaussian direction with ‖r_t‖ = ‖d_t‖ (Stage 2's size per tensor, no direction),
  MODE permute: r_t = d_t with its entries shuffled within the tensor (Stage 2's values, no structure).
Prints the relative size ‖r_t‖ / ‖θ_sft,t‖ of the largest moves."""

import sys

import torch

from lvla.models.checkpoint import load_policy, save_weights

sft_path, logic_path, out, mode, scale, seed = sys.argv[1:7]
sft, normalizer, raw = load_policy(sft_path, "train")
extra = {k: v for k, v in raw.items() if k not in ("weights", "config", "normalization")}  # the method, the step
logic, _, _ = load_policy(logic_path, "train")
g = torch.Generator().manual_seed(int(seed))
state, moved = sft.state_dict(), {}
for name, theta in logic.state_dict().items():
    base = state[name]
    if not base.is_floating_point():
        continue
    d = theta - base
    if mode == "ipo":
        r = d
    elif mode == "gauss":
        r = torch.randn(d.shape, generator=g, dtype=d.dtype)
        r = r * (d.norm() / r.norm()) if float(d.norm()) > 0 else torch.zeros_like(d)
    elif mode == "permute":
        r = d.flatten()[torch.randperm(d.numel(), generator=g)].view_as(d)
    else:
        raise SystemExit(f"MODE: ipo, gauss or permute, got {mode!r}")
    state[name] = base + float(scale) * r
    moved[name] = float((float(scale) * r).norm() / base.norm().clamp_min(1e-12))
save_weights(out, state, sft.cfg, normalizer, extra)
top = sorted(moved.items(), key=lambda kv: -kv[1])[:5]
print(mode, scale, seed, "largest relative moves:", ", ".join(f"{k} {v:.4f}" for k, v in top))
