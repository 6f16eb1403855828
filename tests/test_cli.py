"""The lvla command: params check and apply."""

from __future__ import annotations

import shutil
from pathlib import Path

import yaml

from lvla import config
from lvla.cli import main

ROOT = Path(__file__).resolve().parents[1]


def test_params_check_valid_and_overlay(capsys, monkeypatch):
    monkeypatch.chdir(ROOT)
    assert main(["params", "check"]) == 0
    assert main(["params", "check", "profiles/tiny.yaml"]) == 0
    assert "params.yaml + profiles/tiny.yaml: valid" in capsys.readouterr().out
    assert main(["params", "check", "profiles/quick.yaml"]) == 0
    assert main(["params", "check", "profiles/seeds.yaml"]) == 0


def test_params_check_reports_bad_file(tmp_path, capsys):
    bad = tmp_path / "params.yaml"
    bad.write_text("seed: 0\nformulas:\n  min_windw: 3\n")
    assert main(["params", "check", str(bad), "--base", str(bad)]) == 2
    assert "formulas.min_windw: unknown key (did you mean 'formulas.min_window'?)" in capsys.readouterr().err


def test_params_apply_writes_the_merged_validated_file(tmp_path):
    base = tmp_path / "params.yaml"
    shutil.copy(ROOT / "params.yaml", base)
    assert main(["params", "apply", str(ROOT / "profiles/tiny.yaml"), "--base", str(base)]) == 0
    applied = config.load(base)
    assert applied == config.load(ROOT / "params.yaml", ROOT / "profiles/tiny.yaml")
    assert yaml.safe_load(base.read_text())["formulas"]["per_structure"]["train"] == 2


def test_params_apply_refuses_an_invalid_profile(tmp_path, capsys):
    base = tmp_path / "params.yaml"
    shutil.copy(ROOT / "params.yaml", base)
    before = base.read_text()
    profile = tmp_path / "p.yaml"
    profile.write_text("formulas:\n  min_window: 0\n")
    assert main(["params", "apply", str(profile), "--base", str(base)]) == 2
    assert base.read_text() == before
    assert "formulas.min_window" in capsys.readouterr().err


def test_artifact_defaults_are_where_dvc_yaml_puts_them():
    from lvla.commands.common import ARTIFACT_DEFAULTS

    paths = yaml.safe_load((ROOT / "dvc.yaml").read_text())["vars"][0]["art"]
    assert all(paths[name] == default for name, default in ARTIFACT_DEFAULTS.items())


def test_sweep_prints_and_writes_the_table_from_saved_dvc_json(tmp_path, capsys):
    import json

    seen = {k: 50.0 for k in ("stl_sat", "nl_task", "collision")} | {
        f"{k}_ci": [45.0, 55.0] for k in ("stl_sat", "nl_task", "collision")
    }
    state = {
        "rev": "0123456789",
        "name": None,
        "data": {
            "params": {"params.yaml": {"data": {"seed": 0}}},
            "metrics": {"reports/metrics/logic_vla.json": {"data": {"seen": seen}}},
        },
    }
    shown = tmp_path / "exps.json"
    shown.write_text(json.dumps([state]))
    assert main(["sweep", "logic_vla", "--json", str(shown), "--out", str(tmp_path / "t.md")]) == 0
    assert "| 0123456 (baseline) | (the default) | – | 50.0 [45.0, 55.0]" in capsys.readouterr().out
    assert (tmp_path / "t.md").read_text().startswith("| experiment |")
    assert main(["sweep", "stl_sft", "--json", str(shown)]) == 2
    assert "no finished experiment evaluated 'stl_sft'" in capsys.readouterr().err
