"""Beside the model (as LeRobot's processors): normalisation, tokenisation and formula graphs.

Actions are absolute positions (m), the paper's; states are (x, y, z, yaw, vx, vy, vz). The policy
models a chunk as offsets from the position p_τ at the query, a_k − p_τ (openpi's delta-action
transform), standardised per chunk index k and axis: what the network must resolve is a few
decimetres of motion, not a position anywhere in a 10 m room (absolute positions standardised by
room-scale statistics left the first action less precise than holding still; docs/architecture.md).
States are standardised per dimension. All statistics come from the training demonstrations and
are stored in every checkpoint, so a policy always sees data scaled as it was trained.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
import torch

from lvla.models.policy import PolicyConfig
from lvla.models.scene import SceneTokens, scene_batch
from lvla.models.tokenizer import Tokenizer
from lvla.scenes.model import Warehouse
from lvla.stl.graph import Graph, GraphBatch, batch_graphs, graph_tensors


def _tensor(values: np.ndarray, like: torch.Tensor) -> torch.Tensor:
    """A float32 copy on ``like``'s device (a copy: the statistics are read-only arrays)."""
    return torch.tensor(values, dtype=torch.float32, device=like.device)


@dataclass(frozen=True, eq=False)
class Normalizer:
    """Mean and std of the action offsets a_k − p_τ, (K, 3) per chunk index (or (3,) broadcast over k), and of
    the states (7,); float64 arrays, stored in every checkpoint as lists (:meth:`to_dict` / :meth:`from_dict`)."""

    action_mean: np.ndarray
    action_std: np.ndarray
    state_mean: np.ndarray
    state_std: np.ndarray

    FIELDS: ClassVar[tuple[str, ...]] = ("action_mean", "action_std", "state_mean", "state_std")
    STD_FLOOR: ClassVar[float] = 1e-3  # a constant dimension would divide by zero

    def __post_init__(self) -> None:
        for name in self.FIELDS:
            array = np.array(getattr(self, name), dtype=np.float64)
            array.flags.writeable = False
            object.__setattr__(self, name, array)

    @classmethod
    def fit(cls, offsets: np.ndarray, states: np.ndarray) -> Normalizer:
        """From chunk offsets a_k − p_τ (N, K, 3) and states (N, 7)."""
        offsets, states = np.asarray(offsets, dtype=float), np.asarray(states, dtype=float)
        return cls(
            offsets.mean(axis=0),
            np.maximum(offsets.std(axis=0), cls.STD_FLOOR),
            states.mean(axis=0),
            np.maximum(states.std(axis=0), cls.STD_FLOOR),
        )

    def to_dict(self) -> dict[str, list]:
        return {name: getattr(self, name).tolist() for name in self.FIELDS}

    @classmethod
    def from_dict(cls, data: dict[str, list]) -> Normalizer:
        return cls(*(data[name] for name in cls.FIELDS))

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Normalizer) and all(
            np.array_equal(getattr(self, n), getattr(other, n)) for n in self.FIELDS
        )

    __hash__ = None  # mutable-looking arrays: not hashable

    def actions(self, metres: np.ndarray | torch.Tensor, origin: np.ndarray | torch.Tensor) -> torch.Tensor:
        """Chunks (B, K, 3) of absolute positions → normalised offsets from ``origin`` (B, 3)."""
        metres = torch.as_tensor(metres, dtype=torch.float32)
        origin = torch.as_tensor(origin, dtype=torch.float32).to(metres.device)
        return (metres - origin[:, None] - _tensor(self.action_mean, metres)) / _tensor(self.action_std, metres)

    def positions(self, actions: torch.Tensor, origin: np.ndarray | torch.Tensor) -> torch.Tensor:
        """Inverse of :meth:`actions`, differentiable: normalised offsets → absolute positions (m)."""
        origin = torch.as_tensor(origin, dtype=torch.float32).to(actions.device)
        return actions * _tensor(self.action_std, actions) + _tensor(self.action_mean, actions) + origin[:, None]

    def metres(self, actions: torch.Tensor, origin: np.ndarray | torch.Tensor) -> np.ndarray:
        """:meth:`positions` as a numpy array (what the simulator executes)."""
        return self.positions(actions.detach().cpu(), origin).numpy()

    def states(self, states: np.ndarray | torch.Tensor) -> torch.Tensor:
        states = torch.as_tensor(states, dtype=torch.float32)
        return (states - _tensor(self.state_mean, states)) / _tensor(self.state_std, states)


def state_features(states: np.ndarray, steps: np.ndarray, use_time: bool) -> np.ndarray:
    """(B, 8 or 9): x, y, z, sin ψ, cos ψ, vx, vy, vz (and the episode step) from raw (B, 7) states.

    The heading enters as its sine and cosine, so the policy sees no jump where ψ wraps at ±π.
    """
    states = np.asarray(states, dtype=np.float64)
    yaw = states[:, 3:4]
    parts = [states[:, :3], np.sin(yaw), np.cos(yaw), states[:, 4:7]]
    if use_time:
        parts.append(np.asarray(steps, dtype=np.float64).reshape(-1, 1))
    return np.concatenate(parts, axis=1)


class Processor:
    """Raw observations to the policy's batch dictionary."""

    def __init__(self, cfg: PolicyConfig, normalizer: Normalizer, signals: Sequence[str] = ("x", "y", "z")) -> None:
        self.cfg, self.normalizer, self.signals = cfg, normalizer, tuple(signals)
        self.tokenizer = Tokenizer(signals)
        if len(self.tokenizer) > cfg.vocab_size:
            raise ValueError(f"the tokenizer has {len(self.tokenizer)} tokens, more than vocab_size={cfg.vocab_size}")
        self._graphs: dict[str, Graph] = {}
        self._scenes: dict[int, SceneTokens] = {}

    def graphs(self, formulas: Sequence[str]) -> GraphBatch:
        """The formulas' syntax graphs as one batch (each formula's graph is built once and cached)."""
        for f in formulas:
            if f not in self._graphs:
                self._graphs[f] = graph_tensors(f, self.signals)
        return batch_graphs([self._graphs[f] for f in formulas])

    def scene(self, warehouse: Warehouse) -> SceneTokens:
        """The asset tokens of ``warehouse`` (built once per warehouse and cached)."""
        if warehouse.env_id not in self._scenes:
            self._scenes[warehouse.env_id] = SceneTokens.of(warehouse, self.tokenizer)
        return self._scenes[warehouse.env_id]

    def observations(
        self,
        ego: np.ndarray,
        room: np.ndarray,
        instructions: Sequence[str],
        formulas: Sequence[str] | None,
        states: np.ndarray,
        steps: np.ndarray,
        warehouses: Sequence[Warehouse],
    ) -> dict:
        """Frames uint8 (B, R, R, 3) per camera, texts, formula texts (unused by the none variant), raw states
        (B, 7) = (x, y, z, ψ, vx, vy, vz) at episode steps (B,), and each sample's warehouse (its asset tokens)."""
        features = state_features(states, steps, self.cfg.use_time)
        batch = {
            "ego": torch.as_tensor(np.asarray(ego)),
            "room": torch.as_tensor(np.asarray(room)),
            "state": self.normalizer.states(features),
        }
        if self.cfg.scene_input != "none":
            named = instructions if self.cfg.scene_input == "referenced" else None
            batch |= scene_batch([self.scene(w) for w in warehouses], np.asarray(states)[:, :3], named)
        return batch | self.prompt(instructions, formulas)

    def prompt(self, instructions: Sequence[str], formulas: Sequence[str] | None) -> dict:
        """The batch entries that carry the instruction l and the formula φ (the text tokens, and φ's graph in the
        graph variant): the only ones a formula changes, so a term that scores one observation under another φ
        swaps these over the observation's batch instead of building it again (frames, states and scene alike)."""
        text_formulas = formulas if self.cfg.spec_input == "text" else None
        ids, mask = self.tokenizer.encode(instructions, self.cfg.text_tokens, text_formulas)
        out = {"text_ids": ids, "text_mask": mask}
        if self.cfg.spec_input == "graph":
            if formulas is None:
                raise ValueError("the graph variant needs the formulas")
            out["spec_graph"] = self.graphs(formulas)
        return out
