"""A method's optim overrides laid over train.common."""

from __future__ import annotations

import copy

import pytest

from lvla import config
from lvla.train.objectives import ObjectiveConfig
from lvla.train.settings import objective_settings, optimisation
from tests.defaults import PARAMS


def test_a_method_overrides_train_common_for_itself_only():
    data = copy.deepcopy(PARAMS.model_dump(mode="json"))
    data["train"]["methods"]["stl_sft"]["optim"] = {"lr": 1e-5, "batch_size": 7}
    train = config.validate(data).train
    sft = optimisation(train.common, train.methods["stl_sft"])
    assert (sft.lr, sft.batch_size, sft.warmup) == (1e-5, 7, train.common.warmup)
    smooth = optimisation(train.common, train.methods["smooth_1x"])
    assert vars(smooth) == train.common.model_dump() | train.methods["smooth_1x"].optim


def test_a_stage_2_method_overrides_its_objective_for_itself_only():
    data = copy.deepcopy(PARAMS.model_dump(mode="json"))
    data["train"]["methods"]["logic_vla"]["optim"] = {"lr": 3e-5, "beta": 5.0, "anchor_weight": 2.0}
    train = config.validate(data).train
    own = ObjectiveConfig.from_params(train, "logic_vla")
    assert (own.ipo_beta, own.anchor_weight, own.ipo_margin) == (5.0, 2.0, train.objectives.ipo.margin)
    assert optimisation(train.common, train.methods["logic_vla"]).lr == 3e-5
    other = ObjectiveConfig.from_params(train, "prompt_logic_vla")
    assert (other.ipo_beta, other.anchor_weight) == (train.objectives.ipo.beta, train.objectives.ipo.anchor_weight)
    ipo = objective_settings(train.objectives.ipo, train.methods["logic_vla"])
    assert vars(ipo) == train.objectives.ipo.model_dump() | {"beta": 5.0, "anchor_weight": 2.0}


def test_a_method_can_set_an_optional_objective_key_back_to_null():
    data = copy.deepcopy(PARAMS.model_dump(mode="json"))
    data["train"]["objectives"]["ipo"]["window_gap"] = 1.0
    data["train"]["methods"]["logic_vla"]["optim"] = {"window_gap": None}
    train = config.validate(data).train
    assert ObjectiveConfig.from_params(train, "logic_vla").window_gap is None
    assert ObjectiveConfig.from_params(train, "prompt_logic_vla").window_gap == 1.0
    data["train"]["methods"]["logic_vla"]["optim"] = {"lr": None}
    with pytest.raises(config.ParamsError, match="optim.lr"):
        config.validate(data)


def test_flow_draws_per_context_are_read_for_flow_matching_methods_only():
    data = copy.deepcopy(PARAMS.model_dump(mode="json"))
    data["train"]["objectives"]["flow_matching"]["noise_draws"] = 3
    data["train"]["methods"]["base"]["optim"] = {"noise_draws": 2}
    train = config.validate(data).train
    draws = {name: ObjectiveConfig.from_params(train, name).noise_draws for name in ("base", "stl_sft", "smooth_1x")}
    assert draws == {"base": 2, "stl_sft": 3, "smooth_1x": 1}  # the smooth objective draws once, as before


def test_shared_starts_are_read_for_flow_matching_methods_only():
    data = copy.deepcopy(PARAMS.model_dump(mode="json"))
    data["train"]["objectives"]["flow_matching"]["shared_starts"] = 2
    data["train"]["methods"]["stl_sft"]["optim"] = {"shared_starts": 4}
    train = config.validate(data).train
    shared = {
        n: ObjectiveConfig.from_params(train, n).shared_starts for n in ("stl_sft", "sft_random_encoder", "smooth_1x")
    }
    assert shared == {"stl_sft": 4, "sft_random_encoder": 2, "smooth_1x": 0}  # the smooth objective keeps D⁺ as it is
    data["train"]["methods"]["stl_sft"]["optim"] = {"shared_weight": 5}
    train = config.validate(data).train
    weights = {n: ObjectiveConfig.from_params(train, n).shared_weight for n in ("stl_sft", "sft_random_encoder")}
    assert weights == {"stl_sft": 5, "sft_random_encoder": 1}
