"""Stage `train@<method>`'s wiring: the files a method starts from and trains on must be its own."""

from __future__ import annotations

import sys
from pathlib import Path
from types import SimpleNamespace

import pytest

from lvla import config
from lvla.errors import ParamsError
from tests.defaults import ROOT

sys.path.insert(0, str(ROOT / "pipeline"))
import train as train_stage  # noqa: E402  (the stage script, beside _common)

PARAMS = config.load(ROOT / "params.yaml")
D = Path("artifacts/crate/trajectories.parquet")


def _io(key: str, **paths: str) -> SimpleNamespace:
    m = PARAMS.train.methods[key]
    given = {"init": m.init_artifact, "stl_encoder": m.encoder_artifact, "data": m.data_artifact} | paths
    return SimpleNamespace(
        key=key,
        trajectories=D,
        checkpoint=Path("artifacts/models") / f"{key}.pt",
        encoder=Path("artifacts/models/stl_encoder.pt"),
        **{k: Path(v) for k, v in given.items()},
    )


@pytest.mark.parametrize("key", sorted(PARAMS.train.methods))
def test_every_default_method_names_its_own_files(key):
    assert train_stage._method(PARAMS, _io(key)) is PARAMS.train.methods[key]


def test_a_base_trained_on_anything_but_d_is_refused():
    with pytest.raises(ParamsError, match=r"train\.methods\.base\.data_artifact: must be .*trajectories"):
        train_stage._method(PARAMS, _io("base", data="artifacts/curate/demos.parquet"))


def test_a_wrong_start_is_refused():
    with pytest.raises(ParamsError, match=r"train\.methods\.logic_vla\.init_artifact"):
        train_stage._method(PARAMS, _io("logic_vla", init="artifacts/models/base.pt"))
