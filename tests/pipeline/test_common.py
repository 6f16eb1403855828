"""The stage wiring: paths from the command line, params as dvc.yaml lists them, one line for every user error."""

from __future__ import annotations

import importlib
import os
import pkgutil
import sys
from pathlib import Path

import pytest
import yaml

import lvla
from lvla import config
from lvla.errors import LvlaError
from lvla.stl.parser import STLSyntaxError
from tests.defaults import ROOT, params_with

sys.path.insert(0, str(ROOT / "pipeline"))
import _common  # noqa: E402  (the stage scripts' shared module lives beside them)

EVERYTHING = config.load(ROOT / "params.yaml").model_dump(mode="json")


def test_dvc_params_resolve_a_foreach_item():
    keys = _common.dvc_params("train@logic_vla", EVERYTHING, ROOT / "dvc.yaml")
    assert {"train.common", "train.objectives.ipo", "train.methods.logic_vla", "encoder.architecture"} <= set(keys)
    assert "train.objectives.smooth" not in keys and "encoder" not in keys
    assert "train.objectives.flow_matching" in _common.dvc_params("train@base", EVERYTHING, ROOT / "dvc.yaml")
    assert _common.dvc_params("render", EVERYTHING, ROOT / "dvc.yaml") == [
        "rate_hz",
        "render",
        "sim.heading_smoothing",
        "monitor.episode_steps",
    ]


def test_unknown_stages_and_items_are_named():
    with pytest.raises(LvlaError, match="no stage 'trian'"):
        _common.dvc_params("trian@base", EVERYTHING, ROOT / "dvc.yaml")
    with pytest.raises(LvlaError, match="has no item 'nope'"):
        _common.dvc_params("train@nope", EVERYTHING, ROOT / "dvc.yaml")


def test_logged_params_are_exactly_the_listed_keys():
    logged = _common.logged_params(["seed", "sim.heading_smoothing", "train.methods.base"], EVERYTHING)
    assert logged == {
        "seed": EVERYTHING["seed"],
        "sim": {"heading_smoothing": EVERYTHING["sim"]["heading_smoothing"]},
        "train": {"methods": {"base": EVERYTHING["train"]["methods"]["base"]}},
    }


def test_every_path_comes_from_the_command_line():
    io = _common.stage_io(
        ["base", "--checkpoint", "a/b.pt", "--train-state", "s.pt"], ("checkpoint", "train_state"), keyed=True
    )
    assert io.key == "base" and io.checkpoint == Path("a/b.pt") and io.train_state == Path("s.pt")
    with pytest.raises(SystemExit):
        _common.stage_io([], ("bank",), keyed=False)


def test_no_stage_script_holds_a_path_literal():
    for script in sorted((ROOT / "pipeline").glob("*.py")):
        text = script.read_text()
        assert "artifacts/" not in text and "reports/" not in text, f"{script.name}: a path belongs in dvc.yaml"


def _user_errors() -> list[type[LvlaError]]:
    for module in pkgutil.walk_packages(lvla.__path__, "lvla."):
        importlib.import_module(module.name)
    found, todo = [], [LvlaError]
    while todo:
        cls = todo.pop()
        found.append(cls)
        todo.extend(cls.__subclasses__())
    return sorted(set(found), key=lambda c: c.__name__)


def _instance(cls: type[LvlaError]) -> LvlaError:
    return cls("x >= ", 5, "expected a number") if cls is STLSyntaxError else cls("what is wrong, and how to fix it")


@pytest.fixture
def stage_dir(tmp_path, monkeypatch):
    (tmp_path / "params.yaml").write_text(params_with({"tracking": {"enabled": False}}))
    (tmp_path / "dvc.yaml").write_text(yaml.safe_dump({"stages": {"probe": {"cmd": "x", "params": ["seed"]}}}))
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "argv", ["probe.py", "--out", "o.txt"])
    return tmp_path


@pytest.mark.parametrize("cls", _user_errors(), ids=lambda c: c.__name__)
def test_every_user_error_ends_the_stage_with_its_message_and_no_traceback(cls, stage_dir, capsys):
    error = _instance(cls)

    def body(params, tracker, io):
        raise error

    with pytest.raises(SystemExit) as done:
        _common.run_stage("probe", body, paths=("out",))
    err = capsys.readouterr().err
    assert done.value.code == 1 and done.value.__cause__ is None and done.value.__suppress_context__
    assert err == f"stage probe failed: {error}\n" and "Traceback" not in err
    assert len(_user_errors()) >= 10  # LvlaError, its two generic kinds and every module's own


def test_the_stage_records_exactly_its_dvc_params(stage_dir, capsys):
    seen = {}

    def body(params, tracker, io):
        seen.update(tracker.params)
        return "done"

    _common.run_stage("probe", body, paths=("out",))
    assert seen == {"seed": EVERYTHING["seed"]} and "probe: done" in capsys.readouterr().out


def test_own_src_first_names_this_copy_for_the_process_and_its_workers(monkeypatch, tmp_path):
    monkeypatch.setattr(sys, "path", list(sys.path))
    monkeypatch.setenv("PYTHONPATH", "/elsewhere")
    _common.own_src_first(tmp_path)
    assert sys.path[0] == str(tmp_path)
    assert os.environ["PYTHONPATH"].split(os.pathsep) == [str(tmp_path), "/elsewhere"]
    monkeypatch.delenv("PYTHONPATH")
    _common.own_src_first(tmp_path)
    assert os.environ["PYTHONPATH"] == str(tmp_path)
    assert _common.SRC == ROOT / "src"


def test_loaded_sources_are_the_script_and_the_imported_lvla_modules():
    import lvla.train.loop  # noqa: F401  (imported, so it must be listed)

    sources = _common.loaded_sources(str(ROOT / "pipeline" / "train.py"))
    package = (ROOT / "src" / "lvla").resolve()
    assert (ROOT / "pipeline" / "train.py").resolve() in sources
    assert package / "train" / "loop.py" in sources
    assert all(p == (ROOT / "pipeline" / "train.py").resolve() or p.is_relative_to(package) for p in sources)
