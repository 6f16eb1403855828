"""What a diagnosis runs with: the eval's own settings and seeds, and the counterfactual closed-loop variants.

A :class:`Variant` changes one thing of the eval at a time: the actions executed per query
(``apq=N``), the disturbance (``sigma_w=X``) or the scale of the flow-matching noise (``noise=X``:
0 integrates the ODE from x_1 = 0). The default variant is the eval itself, bit for bit.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from lvla.errors import ParamsError
from lvla.evaluate.rollout import EvalConfig

VARIANT_KEYS = {"apq": "actions_per_query", "sigma_w": "sigma_w", "noise": "noise_scale"}


@dataclass(frozen=True)
class DiagnoseConfig:
    """The eval's rollout settings, the global seed (every diagnostic stream derives from it) and the signals."""

    eval: EvalConfig
    seed: int
    signals: tuple[str, ...]

    @classmethod
    def from_params(cls, params: Any) -> DiagnoseConfig:
        """The settings of ``eval@<method>`` (:meth:`EvalConfig.from_params`), ``seed`` and ``stl.signals``."""
        return cls(EvalConfig.from_params(params), int(params.seed), tuple(params.stl.signals))


@dataclass(frozen=True)
class Variant:
    """One counterfactual closed loop; None keeps the eval's value."""

    name: str = "eval"
    actions_per_query: int | None = None
    sigma_w: float | None = None
    noise_scale: float | None = None

    def settings(self, s: EvalConfig, chunk: int) -> EvalConfig:
        """The eval's settings with this variant's changes; the executed actions must fit in the chunk."""
        apq = s.actions_per_query if self.actions_per_query is None else self.actions_per_query
        if not 1 <= apq <= chunk:
            raise ParamsError(f"--variants {self.name}: actions per query must lie in [1, {chunk}] (policy.chunk)")
        sim = s.sim if self.sigma_w is None else replace(s.sim, sigma_w=self.sigma_w)
        noise = s.noise_scale if self.noise_scale is None else self.noise_scale
        return replace(s, actions_per_query=apq, sim=sim, noise_scale=noise)


def parse_variant(text: str) -> Variant:
    """``apq=20``, ``sigma_w=0`` or ``noise=0.5`` as a :class:`Variant` named ``text``."""
    key, sep, value = text.partition("=")
    if not sep or key not in VARIANT_KEYS:
        raise ParamsError(f"--variants: {text!r} is not one of {', '.join(k + '=<value>' for k in VARIANT_KEYS)}")
    try:
        number = int(value) if key == "apq" else float(value)
    except ValueError:
        raise ParamsError(f"--variants: {text!r}: {value!r} is not a number") from None
    if number < 0:
        raise ParamsError(f"--variants: {text!r} must not be negative")
    return Variant(text, **{VARIANT_KEYS[key]: number})


def parse_variants(text: str | None) -> tuple[Variant, ...]:
    """A comma-separated list of variants (none for None or an empty string)."""
    return tuple(parse_variant(t.strip()) for t in (text or "").split(",") if t.strip())
