"""A method's optimisation settings: the shared ``train.common`` values with the method's own ``optim`` overrides."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any


def optimisation(common: Any, method: Any) -> SimpleNamespace:
    """``common`` (the ``train.common`` section) with ``method.optim`` (a ``train.methods`` entry) laid over it.

    The base trains from scratch and the post-training stages fine-tune, so they need different learning
    rates and batches; an override lives in the method's own entry so that changing it reruns that method only.
    """
    return SimpleNamespace(**(dict(common) | dict(method.optim)))
