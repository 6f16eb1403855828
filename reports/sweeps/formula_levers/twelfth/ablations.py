"""Issue 32 Must 5: does each ablation point the paper's way? Paired differences (the paper's variant − the ablated
one) in STL Sat and NL task on the same rollouts, per split, from the run's eval@ rollouts, with the report's
bootstrap and McNemar test (lvla.evaluate.metrics.paired_difference).

usage: ablations.py [ARTIFACTS_EVAL_DIR] [PARAMS]  (defaults: artifacts/eval, params.yaml)"""

import sys
from pathlib import Path

import pandas as pd

from lvla import config
from lvla.evaluate.metrics import paired_difference
from lvla.seeds import derive_seed

EVAL = Path(sys.argv[1] if len(sys.argv) > 1 else "artifacts/eval")
params = config.load(Path(sys.argv[2] if len(sys.argv) > 2 else "params.yaml"))
PAIRS = [
    ("pretrained over random encoder (STL-SFT)", "stl_sft", "sft_random_encoder"),
    ("graph over text prompt (STL-SFT)", "stl_sft", "prompt_sft"),
    ("graph over text prompt (Logic-VLA)", "logic_vla", "prompt_logic_vla"),
    ("prefix over action expert (STL-SFT)", "stl_sft", "action_expert_sft"),
    ("prefix over action expert (Logic-VLA)", "logic_vla", "action_expert_logic_vla"),
]
SPLITS = ["seen", "unseen_parameter", "unseen_structure"]
e = params.eval
print("| ablation (paper's variant − ablated) | measure | Seen | Unseen Parameter | Unseen Structure |")
print("|---|---|---|---|---|")
for name, a, b in PAIRS:
    ra, rb = (pd.read_parquet(EVAL / m / "rollouts.parquet") for m in (a, b))
    seed = derive_seed(params.seed, "report", "paired", b) % 2**32
    for column, label in (("stl_sat", "STL Sat"), ("nl_task", "NL task")):
        cells = []
        for split in SPLITS:
            d = paired_difference(
                ra[ra.split == split], rb[rb.split == split], seed, column, e.bootstrap_resamples, e.confidence
            )
            cells.append(f"{d['difference']:+.1f} [{d['ci'][0]:+.1f}, {d['ci'][1]:+.1f}]")
        print(f"| {name} | {label} | " + " | ".join(cells) + " |")
