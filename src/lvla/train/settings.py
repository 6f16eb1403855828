"""A method's settings: the shared ``train.common`` and ``train.objectives.<objective>`` values with the
method's own ``optim`` overrides laid over them."""

from __future__ import annotations

from types import SimpleNamespace
from typing import Any


def _laid_over(section: Any, method: Any) -> SimpleNamespace:
    """``section``'s values, each replaced by ``method.optim``'s value for the same key where it has one."""
    values = dict(section)
    return SimpleNamespace(**(values | {k: v for k, v in dict(method.optim).items() if k in values}))


def optimisation(common: Any, method: Any) -> SimpleNamespace:
    """``common`` (the ``train.common`` section) with ``method.optim`` (a ``train.methods`` entry) laid over it.

    The base trains from scratch and the post-training stages fine-tune, so they need different learning
    rates and batches; an override lives in the method's own entry so that changing it reruns that method only.
    """
    return _laid_over(common, method)


def objective_settings(section: Any, method: Any) -> SimpleNamespace:
    """The method's ``train.objectives.<objective>`` section with its ``optim`` overrides of that section's keys
    (e.g. β or λ for one Stage-2 method only, so a sweep over them reruns that method alone)."""
    return _laid_over(section, method)
