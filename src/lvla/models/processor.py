"""Beside the model (as LeRobot's processors): normalisation, tokenisation and formula graphs.

Actions are absolute positions (m) and states (x, y, z, yaw, vx, vy, vz); both are standardised
per dimension with statistics of the training demonstrations, stored in every checkpoint so a
policy always sees data scaled as it was trained.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import torch

from lvla.models.policy import PolicyConfig
from lvla.models.tokenizer import Tokenizer
from lvla.stl.graph import to_data


@dataclass(frozen=True)
class Normalizer:
    """Per-dimension mean and std of actions (3,) and states (7,)."""

    action_mean: tuple[float, ...]
    action_std: tuple[float, ...]
    state_mean: tuple[float, ...]
    state_std: tuple[float, ...]

    @classmethod
    def fit(cls, positions: np.ndarray, states: np.ndarray) -> Normalizer:
        """From all positions (N, 3) and states (N, 7) of the training data; a std floor keeps constants finite."""

        def stats(x: np.ndarray) -> tuple[tuple[float, ...], tuple[float, ...]]:
            return tuple(map(float, x.mean(axis=0))), tuple(map(float, np.maximum(x.std(axis=0), 1e-3)))

        (am, as_), (sm, ss) = stats(np.asarray(positions)), stats(np.asarray(states))
        return cls(am, as_, sm, ss)

    def actions(self, metres: np.ndarray | torch.Tensor) -> torch.Tensor:
        return (torch.as_tensor(metres, dtype=torch.float32) - torch.tensor(self.action_mean)) / torch.tensor(
            self.action_std
        )

    def metres(self, actions: torch.Tensor) -> np.ndarray:
        return (actions * torch.tensor(self.action_std) + torch.tensor(self.action_mean)).numpy()

    def states(self, states: np.ndarray | torch.Tensor) -> torch.Tensor:
        return (torch.as_tensor(states, dtype=torch.float32) - torch.tensor(self.state_mean)) / torch.tensor(
            self.state_std
        )

    def to_dict(self) -> dict[str, list[float]]:
        return {k: list(getattr(self, k)) for k in ("action_mean", "action_std", "state_mean", "state_std")}

    @classmethod
    def from_dict(cls, data: dict[str, list[float]]) -> Normalizer:
        return cls(*(tuple(data[k]) for k in ("action_mean", "action_std", "state_mean", "state_std")))


class Processor:
    """Raw observations to the policy's batch dictionary."""

    def __init__(self, cfg: PolicyConfig, normalizer: Normalizer, signals: Sequence[str] = ("x", "y", "z")) -> None:
        self.cfg, self.normalizer, self.signals = cfg, normalizer, tuple(signals)
        self.tokenizer = Tokenizer(signals)
        if len(self.tokenizer) > cfg.vocab_size:
            raise ValueError(f"the tokenizer has {len(self.tokenizer)} tokens, more than vocab_size={cfg.vocab_size}")
        self._graphs: dict[str, object] = {}

    def graphs(self, formulas: Sequence[str]):  # noqa: ANN201 (torch_geometric Batch)
        """The formulas' syntax graphs as one Batch (each formula's graph is built once and cached)."""
        from torch_geometric.data import Batch

        for f in formulas:
            if f not in self._graphs:
                self._graphs[f] = to_data(f, self.signals)
        return Batch.from_data_list([self._graphs[f] for f in formulas])

    def observations(
        self,
        ego: np.ndarray,
        room: np.ndarray,
        instructions: Sequence[str],
        formulas: Sequence[str] | None,
        states: np.ndarray,
    ) -> dict:
        """Frames uint8 (B, R, R, 3) per camera, texts, formula texts (unused by the none variant), states (B, 7)."""
        text_formulas = formulas if self.cfg.spec_input == "text" else None
        ids, mask = self.tokenizer.encode(instructions, self.cfg.text_tokens, text_formulas)
        batch = {"ego": torch.as_tensor(np.asarray(ego)), "room": torch.as_tensor(np.asarray(room)),
                 "text_ids": ids, "text_mask": mask, "state": self.normalizer.states(states)}  # fmt: skip
        if self.cfg.spec_input == "graph":
            if formulas is None:
                raise ValueError("the graph variant needs the formulas")
            batch["spec_graph"] = self.graphs(formulas)
        return batch
