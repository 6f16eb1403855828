"""python wp_norm.py NAME... : the Frobenius norm of each seed's spec projection W_p (Z_φ -> spec tokens) in /tmp/g44/NAME/seedK/stl_sft.pt,
beside a freshly initialised nn.Linear of the same shape (what `spec_projection_init: random` starts from)."""

import sys

import torch



def w_p(name: str, seed: int) -> torch.Tensor:
    ck = torch.load(f"/tmp/g44/{name}/seed{seed}/stl_sft.pt", map_location="cpu", weights_only=True)
    sd = ck if "spec_projection.weight" in ck else next(v for v in ck.values() if isinstance(v, dict) and "spec_projection.weight" in v)
    return sd["spec_projection.weight"]


weights = {name: [w_p(name, seed) for seed in (1, 2, 3)] for name in sys.argv[1:]}
out_dim, in_dim = next(iter(weights.values()))[0].shape
print(f"random init: {float(torch.nn.Linear(in_dim, out_dim).weight.detach().norm()):.3f}")
for name, ws in weights.items():
    print(name, " ".join(f"{float(w.norm()):.3f}" for w in ws))
