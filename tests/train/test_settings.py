"""A method's optim overrides laid over train.common."""

from __future__ import annotations

import copy

from lvla import config
from lvla.train.settings import optimisation
from tests.defaults import PARAMS


def test_a_method_overrides_train_common_for_itself_only():
    data = copy.deepcopy(PARAMS.model_dump(mode="json"))
    data["train"]["methods"]["stl_sft"]["optim"] = {"lr": 1e-5, "batch_size": 7}
    train = config.validate(data).train
    sft = optimisation(train.common, train.methods["stl_sft"])
    assert (sft.lr, sft.batch_size, sft.warmup) == (1e-5, 7, train.common.warmup)
    smooth = optimisation(train.common, train.methods["smooth_1x"])
    assert vars(smooth) == train.common.model_dump() | train.methods["smooth_1x"].optim
