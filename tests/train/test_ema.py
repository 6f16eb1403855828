"""The moving average of the weights, by hand."""

from __future__ import annotations

import pytest
import torch

from lvla.train.ema import Ema


def test_the_average_follows_the_warm_up_rate_then_the_decay():
    model = torch.nn.Linear(1, 1, bias=False)
    with torch.no_grad():
        model.weight.fill_(1.0)
    ema = Ema(model, decay=0.5)
    assert ema.rate(0) == pytest.approx(0.1) and ema.rate(100) == 0.5  # (1 + t) / (10 + t), capped at the decay
    with torch.no_grad():
        model.weight.fill_(3.0)
    ema.update(model, step=0)  # 0.1 * 1 + 0.9 * 3
    assert ema.shadow["weight"].item() == pytest.approx(2.8)
    ema.update(model, step=100)  # 0.5 * 2.8 + 0.5 * 3
    assert ema.shadow["weight"].item() == pytest.approx(2.9)
    assert ema.averaged(model)["weight"].item() == pytest.approx(2.9) and model.weight.item() == 3.0
    ema.copy_to(model)
    assert model.weight.item() == pytest.approx(2.9)


def test_frozen_parameters_are_not_averaged_and_a_foreign_state_is_refused():
    model = torch.nn.Linear(2, 1)
    model.bias.requires_grad_(False)
    ema = Ema(model, decay=0.9)
    assert set(ema.state_dict()) == {"weight"}
    with pytest.raises(ValueError, match="does not cover"):
        ema.load_state_dict({"bias": torch.zeros(1)})
    with pytest.raises(ValueError, match="decay"):
        Ema(model, decay=1.0)
