"""Every bad demo input gets one message naming it and what would work."""

from __future__ import annotations

import numpy as np
import pytest

from lvla.demo import inputs
from lvla.errors import LvlaError
from lvla.stl.parser import STLSyntaxError
from tests.sim.scenes import one_box

KNOWN = ["base", "stl_sft", "logic_vla", "smooth_1x"]


def test_an_unknown_method_names_the_closest():
    with pytest.raises(inputs.DemoError, match=r"unknown method 'logic_vl': did you mean logic_vla\?"):
        inputs.methods("logic_vl", KNOWN)
    with pytest.raises(inputs.DemoError, match="known: base, logic_vla, smooth_1x, stl_sft"):
        inputs.methods("zzz", KNOWN)
    assert inputs.methods("base, logic_vla", KNOWN) == ["base", "logic_vla"]


def test_env_and_task_out_of_range():
    with pytest.raises(inputs.DemoError, match=r"--env 12: out of range; this build has warehouses 0\.\.9"):
        inputs.env_task(12, 0, range(10), range(6))
    with pytest.raises(inputs.DemoError, match=r"--task 6: out of range; warehouse 3 has tasks 0\.\.5"):
        inputs.env_task(3, 6, range(10), range(6))


def test_a_formula_is_parsed_over_the_policys_signals_or_taken_from_the_bank():
    bank = {4: "eventually[0:10](x >= 1.0)"}
    assert inputs.formula("4", bank, ("x", "y", "z")) == "eventually[0:10](x >= 1.0)"
    with pytest.raises(inputs.DemoError, match=r"no bank formula has this id \(ids 4\.\.4\)"):
        inputs.formula("5", bank, ("x", "y", "z"))
    with pytest.raises(STLSyntaxError, match="position 21: expected a numeric threshold") as err:
        inputs.formula("eventually[0:10](x >=)", bank, ("x", "y", "z"))
    assert isinstance(err.value, LvlaError)
    with pytest.raises(STLSyntaxError, match="unknown signal 'w'; the vocabulary is x, y, z"):
        inputs.formula("always[0:5](w <= 1)", bank, ("x", "y", "z"))


def test_a_start_outside_s_is_refused():
    w = one_box()
    np.testing.assert_allclose(inputs.start(None, w), w.start_box.mean(axis=0))
    inside = w.start_box.mean(axis=0)
    np.testing.assert_allclose(inputs.start(",".join(map(str, inside)), w), inside)
    with pytest.raises(inputs.DemoError, match="outside the start region S"):
        inputs.start("50,50,1", w)
    with pytest.raises(inputs.DemoError, match="three numbers X,Y,Z"):
        inputs.start("1,2", w)


def test_an_output_that_cannot_be_written(tmp_path, monkeypatch):
    assert inputs.output(str(tmp_path / "a.mp4")) == tmp_path / "a.mp4"
    with pytest.raises(inputs.DemoError, match="must end in .mp4 or .gif"):
        inputs.output(str(tmp_path / "a.avi"))
    with pytest.raises(inputs.DemoError, match="does not exist"):
        inputs.output(str(tmp_path / "missing" / "a.mp4"))
    # Root may write anywhere, so the folder's permission is the OS's answer to os.access, stood in for here.
    monkeypatch.setattr(inputs.os, "access", lambda path, mode: False)
    with pytest.raises(inputs.DemoError, match=f"folder {tmp_path} is not writable"):
        inputs.output(str(tmp_path / "a.mp4"))


def test_a_missing_or_stale_checkpoint(tmp_path):
    path = tmp_path / "logic_vla.pt"
    with pytest.raises(inputs.DemoError, match=r"no checkpoint; run `dvc repro train@logic_vla`"):
        inputs.checkpoint(path, "train@logic_vla", None)
    path.write_bytes(b"weights")
    inputs.checkpoint(path, "train@logic_vla", None)
    inputs.checkpoint(path, "train@logic_vla", _md5(b"weights"))
    with pytest.raises(inputs.DemoError, match=r"\(stale\); run `dvc repro train@logic_vla`"):
        inputs.checkpoint(path, "train@logic_vla", "0" * 32)


def _md5(data: bytes) -> str:
    import hashlib

    return hashlib.md5(data).hexdigest()
