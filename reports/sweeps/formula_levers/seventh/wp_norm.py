"""python wp_norm.py NAME... : the Frobenius norm of each seed's spec projection W_p (Z_φ -> spec tokens) in /tmp/g44/NAME/seedK/stl_sft.pt,
beside a freshly initialised nn.Linear of the same shape (what `spec_projection_init: random` starts from)."""

import sys

import torch

print(f"random init: {float(torch.nn.Linear(64, 512).weight.detach().norm()):.3f}")
for name in sys.argv[1:]:
    norms = []
    for seed in (1, 2, 3):
        ck = torch.load(f"/tmp/g44/{name}/seed{seed}/stl_sft.pt", map_location="cpu", weights_only=True)
        sd = ck if "spec_projection.weight" in ck else next(v for v in ck.values() if isinstance(v, dict) and "spec_projection.weight" in v)
        norms.append(float(sd["spec_projection.weight"].norm()))
    print(name, " ".join(f"{x:.3f}" for x in norms))
