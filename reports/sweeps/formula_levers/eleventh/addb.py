"""Adds method logic_vla_b (logic_vla's settings under another key: another training seed) to /tmp/s50/params.yaml."""

from pathlib import Path

path = Path("/tmp/s50/params.yaml")
s = path.read_text()
if "    logic_vla_b:\n" not in s:
    i = s.index("    logic_vla:\n")
    j = s.index("    sft_random_encoder:\n")
    block = s[i:j].replace("    logic_vla:\n", "    logic_vla_b:\n", 1)
    path.write_text(s[:j] + block + s[j:])
