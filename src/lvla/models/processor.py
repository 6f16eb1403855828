"""Beside the model (as LeRobot's processors): normalisation, tokenisation and formula graphs.

Actions are absolute positions (m), the paper's; states are (x, y, z, yaw, vx, vy, vz). The policy
models a chunk as offsets from the position p_τ at the query, a_k − p_τ (openpi's delta-action
transform), standardised per chunk index k and axis: what the network must resolve is a few
decimetres of motion, not a position anywhere in a 10 m room. Modelled as absolute positions
standardised by room-scale statistics, the first action of a trained base policy missed by 0.43 m
on its own training frames, worse than holding still (0.10 m), and closed-loop task success was 1 %.
States are standardised per dimension. All statistics come from the training demonstrations and
are stored in every checkpoint, so a policy always sees data scaled as it was trained.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import torch

from lvla.models.policy import PolicyConfig
from lvla.models.tokenizer import Tokenizer
from lvla.stl.graph import to_data


def _tensor(values: Sequence, like: torch.Tensor | None = None) -> torch.Tensor:
    out = torch.tensor(values, dtype=torch.float32)
    return out if like is None else out.to(like.device)


@dataclass(frozen=True)
class Normalizer:
    """Mean and std of the action offsets, (K, 3) or (3,) broadcast over k, and of the states (7,)."""

    action_mean: tuple
    action_std: tuple
    state_mean: tuple[float, ...]
    state_std: tuple[float, ...]

    @classmethod
    def fit(cls, offsets: np.ndarray, states: np.ndarray) -> Normalizer:
        """From chunk offsets a_k − p_τ (N, K, 3) and states (N, 7); a std floor keeps constants finite."""

        def stats(x: np.ndarray) -> tuple[tuple, tuple]:
            mean, std = x.mean(axis=0), np.maximum(x.std(axis=0), 1e-3)
            return tuple(map(tuple, mean.tolist())) if mean.ndim > 1 else tuple(mean.tolist()), (
                tuple(map(tuple, std.tolist())) if std.ndim > 1 else tuple(std.tolist())
            )

        (am, as_), (sm, ss) = stats(np.asarray(offsets, dtype=float)), stats(np.asarray(states, dtype=float))
        return cls(am, as_, sm, ss)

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
        return (torch.as_tensor(states, dtype=torch.float32) - torch.tensor(self.state_mean)) / torch.tensor(
            self.state_std
        )

    def to_dict(self) -> dict[str, list]:
        return {k: np.asarray(getattr(self, k)).tolist() for k in ("action_mean", "action_std", "state_mean",
                                                                  "state_std")}  # fmt: skip

    @classmethod
    def from_dict(cls, data: dict[str, list]) -> Normalizer:
        def frozen(values: list) -> tuple:
            return tuple(tuple(v) if isinstance(v, list) else v for v in values)

        return cls(*(frozen(data[k]) for k in ("action_mean", "action_std", "state_mean", "state_std")))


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
