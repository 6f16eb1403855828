"""The repository's params.yaml as the library configs tests start from: params.yaml is the one home of values.

``scene_config(clearance=1.0)`` is the default profile's scene config with one field changed.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

import yaml

from lvla import config
from lvla.crate.plan import CrateConfig
from lvla.crate.qp import QPConfig
from lvla.curate.construct import CurateConfig
from lvla.curate.rules import PairRule, SelectionRule
from lvla.models.policy import PolicyConfig
from lvla.models.stl_encoder import EncoderConfig
from lvla.scenes.model import SceneConfig
from lvla.sim.simulator import SimConfig
from lvla.train.loop import LoopConfig
from lvla.train.methods import MethodConfig
from lvla.train.objectives import ObjectiveConfig
from lvla.train.pretrain import PretrainConfig

ROOT = Path(__file__).resolve().parents[1]
PARAMS = config.load(ROOT / "params.yaml")


def params_with(overlay: dict) -> str:
    """The text of params.yaml with ``overlay`` merged on top (a complete params file for a test)."""
    return yaml.safe_dump(config.merge(config.read_yaml(ROOT / "params.yaml"), overlay), sort_keys=False)


def scene_config(**changes: Any) -> SceneConfig:
    return replace(SceneConfig.from_params(PARAMS.scenes), **changes)


def crate_config(**changes: Any) -> CrateConfig:
    return replace(CrateConfig.from_params(PARAMS.crate, PARAMS.rate_hz), **changes)


def qp_config(**changes: Any) -> QPConfig:
    return replace(QPConfig.from_params(PARAMS.crate), **changes)


def sim_config(**changes: Any) -> SimConfig:
    return replace(SimConfig.from_params(PARAMS.sim, PARAMS.rate_hz), **changes)


def encoder_config(**changes: Any) -> EncoderConfig:
    return replace(EncoderConfig.from_params(PARAMS.encoder.architecture, len(PARAMS.stl.signals)), **changes)


def pretrain_config(**changes: Any) -> PretrainConfig:
    return replace(PretrainConfig.from_params(PARAMS.encoder.pretrain, PARAMS.seed), **changes)


def policy_config(**changes: Any) -> PolicyConfig:
    """The default policy config; ``encoder`` may be given as a dict of encoder_config changes."""
    encoder = changes.pop("encoder", {})
    base = PolicyConfig.from_params(
        PARAMS.policy, PARAMS.encoder.architecture, PARAMS.render.resolution, len(PARAMS.stl.signals)
    )
    return replace(base, encoder=encoder_config(**encoder) if isinstance(encoder, dict) else encoder, **changes)


def loop_config(steps: int, **changes: Any) -> LoopConfig:
    return replace(LoopConfig.from_params(PARAMS.train.common, steps), **changes)


def objective_config(**changes: Any) -> ObjectiveConfig:
    """Every objective's settings of the default profile together, with the STL-blind base's λ_ρ = 0."""
    smooth = ObjectiveConfig.from_params(PARAMS.train, "smooth_1x")
    ipo = ObjectiveConfig.from_params(PARAMS.train, "logic_vla")
    merged = replace(ipo, smooth_weight=0.0, smooth_beta=smooth.smooth_beta)
    return replace(merged, **changes)


def method(name: str, **changes: Any) -> MethodConfig:
    """The default profile's method ``name``."""
    return replace(MethodConfig.from_params(name, PARAMS.train.methods[name]), **changes)


def curate_config(**changes: Any) -> CurateConfig:
    return replace(CurateConfig.from_params(PARAMS.curate), **changes)


def selection_rule(**changes: Any) -> SelectionRule:
    return replace(SelectionRule.from_params(PARAMS.curate), **changes)


def pair_rule(**changes: Any) -> PairRule:
    return replace(PairRule.from_params(PARAMS.curate), **changes)
