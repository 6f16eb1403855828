"""DVC reads params.yaml, dvc.yaml and dvc.lock once per stage with ruamel.yaml's safe loader, which takes the C
parser when ruamel.yaml.clib is installed (a no-op `dvc repro` about twice as fast): it must read exactly what the
pure-Python parser reads, or a stage's recorded params would change with the install."""

from __future__ import annotations

from pathlib import Path

import pytest
from ruamel.yaml import YAML

ROOT = Path(__file__).resolve().parents[1]
FILES = ["params.yaml", "dvc.yaml", "dvc.lock", *sorted(str(p.relative_to(ROOT)) for p in ROOT.glob("profiles/*.yaml"))]


def test_the_c_parser_is_installed():
    import _ruamel_yaml  # noqa: F401  (ruamel.yaml.clib, from requirements.txt)


@pytest.mark.parametrize("name", FILES)
def test_the_c_and_the_pure_parser_read_the_same(name):
    text = (ROOT / name).read_text()
    assert YAML(typ="safe").load(text) == YAML(typ="safe", pure=True).load(text)
