"""The STL encoder E_STL(φ) = MeanPool(GCN(G_φ, X_φ)) of the Logic Encoder (TeLoGraF's syntax-graph backbone).

The input is the syntax graph of :mod:`lvla.stl.graph`: one node per operator and predicate, node
features ``[κ (one-hot over 9 operators), t_s, t_e, s (M entries of ±1), c, α]``, edges directed
child → parent, node 0 the root. Messages flow along those edges (a parent aggregates its operands
and itself through the GCN self loop), so after ``layers`` rounds the root has seen its subtree
``layers`` levels deep; the mean pool then summarises every node of the formula.

The raw features mix units, so the module rescales them itself before the first layer:

* t_s, t_e (steps) are divided by ``time_scale``; the sentinel -1 of non-temporal nodes stays
  exactly -1 (a bound a >= 0 maps to a value >= 0, so the sentinel remains recognisable);
* the threshold c (metres) is divided by ``threshold_scale``;
* the one-hot κ, the ±1 signal code and α = -1 pass unchanged.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import torch
from torch import nn

from lvla.stl.graph import OPERATORS, GraphBatch, feature_dim, to_batch
from lvla.stl.syntax import Formula

_K = len(OPERATORS)  # column of t_s; t_e follows, then the signal code, the threshold and α


@dataclass(frozen=True)
class EncoderConfig:
    """Sizes and feature scales of :class:`STLEncoder` (everything a checkpoint needs to rebuild it)."""

    n_signals: int
    """M, the size of the signal vocabulary (sets the feature width ``feature_dim(M)``)."""
    width: int
    """Hidden width of the input projection and of every GCN layer."""
    layers: int
    """Number of GCN message-passing rounds (child → parent)."""
    out_dim: int
    """Dimension of the formula embedding E_STL(φ)."""
    time_scale: float
    """Temporal bounds t_s, t_e (steps) are divided by this; the -1 sentinel is kept as -1."""
    threshold_scale: float
    """Predicate thresholds c (metres) are divided by this."""

    @classmethod
    def from_params(cls, architecture: Any, n_signals: int) -> EncoderConfig:
        """From the ``encoder.architecture`` params section and the size of ``stl.signals``."""
        return cls(
            n_signals,
            architecture.width,
            architecture.layers,
            architecture.out_dim,
            architecture.time_scale,
            architecture.threshold_scale,
        )


class GCNLayer(nn.Module):
    """One graph convolution (Kipf & Welling): h'_i = b + Σ_j (d_i d_j)^(-1/2) W h_j over the edges j → i of
    ``edge_index`` and the self loop i → i, d_i the in-degree of i counting its self loop.

    Its weight (glorot-uniform) and bias (zeros) are named ``lin.weight`` and ``bias``, the names torch-geometric's
    ``GCNConv`` gives them, so an encoder trained before this layer was ours loads unchanged."""

    def __init__(self, width: int) -> None:
        super().__init__()
        self.lin = nn.Linear(width, width, bias=False)
        self.bias = nn.Parameter(torch.zeros(width))
        bound = math.sqrt(6.0 / (2 * width))
        nn.init.uniform_(self.lin.weight, -bound, bound)

    def forward(self, h: torch.Tensor, edge_index: torch.Tensor) -> torch.Tensor:
        loops = torch.arange(h.shape[0], device=h.device)
        source = torch.cat([edge_index[0], loops])
        target = torch.cat([edge_index[1], loops])
        # degrees in fp32 whatever h is: under bf16 autocast h arrives in bf16, and index_add_ wants one dtype
        ones = torch.ones(target.shape[0], device=h.device)
        degree = torch.zeros(h.shape[0], device=h.device).index_add_(0, target, ones)
        scale = degree.rsqrt()
        messages = self.lin(h)[source] * (scale[source] * scale[target])[:, None]
        return torch.zeros_like(messages[: h.shape[0]]).index_add_(0, target, messages) + self.bias


def mean_pool(h: torch.Tensor, batch: torch.Tensor, num_graphs: int) -> torch.Tensor:
    """(num_graphs, width): the mean of every graph's node rows (a graph without nodes gives zeros)."""
    sums = torch.zeros(num_graphs, h.shape[1], dtype=h.dtype, device=h.device).index_add_(0, batch, h)
    counts = torch.zeros(num_graphs, dtype=h.dtype, device=h.device).index_add_(0, batch, torch.ones_like(h[:, 0]))
    return sums / counts.clamp(min=1)[:, None]


class STLEncoder(nn.Module):
    """E_STL: a batch of syntax graphs → one embedding per formula, shape (B, out_dim).

    Input Linear (feature_dim → width) and GELU, then ``layers`` × [:class:`GCNLayer` (width → width, self
    loops, symmetric normalisation) and GELU], :func:`mean_pool` over each graph's nodes, and an output
    Linear (width → out_dim).
    """

    def __init__(self, cfg: EncoderConfig) -> None:
        super().__init__()
        if cfg.n_signals < 1 or cfg.width < 1 or cfg.layers < 1 or cfg.out_dim < 1:
            raise ValueError(f"encoder sizes must be positive, got {cfg}")
        if cfg.time_scale <= 0 or cfg.threshold_scale <= 0:
            raise ValueError(f"encoder feature scales must be positive, got {cfg}")
        self.cfg = cfg
        self.in_dim = feature_dim(cfg.n_signals)
        self.input = nn.Linear(self.in_dim, cfg.width)
        self.convs = nn.ModuleList(GCNLayer(cfg.width) for _ in range(cfg.layers))
        self.act = nn.GELU()
        self.output = nn.Linear(cfg.width, cfg.out_dim)

    def normalise(self, x: torch.Tensor) -> torch.Tensor:
        """Raw node features (V, feature_dim) → rescaled features (V, feature_dim) (see the module docstring)."""
        if x.ndim != 2 or x.shape[1] != self.in_dim:
            raise ValueError(
                f"node features must have shape (V, {self.in_dim}) for {self.cfg.n_signals} signals, "
                f"got {tuple(x.shape)}"
            )
        bounds = x[:, _K : _K + 2]
        bounds = torch.where(bounds == -1.0, bounds, bounds / self.cfg.time_scale)
        threshold = x[:, _K + 2 + self.cfg.n_signals : _K + 3 + self.cfg.n_signals] / self.cfg.threshold_scale
        rest = x[:, _K + 3 + self.cfg.n_signals :]
        return torch.cat([x[:, :_K], bounds, x[:, _K + 2 : _K + 2 + self.cfg.n_signals], threshold, rest], dim=1)

    def embed(self, x: torch.Tensor, edge_index: torch.Tensor, batch: torch.Tensor, num_graphs: int) -> torch.Tensor:
        """E_STL from raw tensors: x (V, feature_dim) float, edge_index (2, E) long child → parent,
        batch (V,) long graph index of every node in [0, num_graphs) → (num_graphs, out_dim)."""
        h = self.act(self.input(self.normalise(x)))
        for conv in self.convs:
            h = self.act(conv(h, edge_index))
        return self.output(mean_pool(h, batch, num_graphs))

    def forward(self, batch: GraphBatch) -> torch.Tensor:
        """A :class:`~lvla.stl.graph.GraphBatch` (x (V, feature_dim), edge_index (2, E), batch (V,)) → (B, out_dim)."""
        return self.embed(batch.x, batch.edge_index, batch.batch, batch.num_graphs)

    def encode(self, formulas: Sequence[str | Formula], signals: Sequence[str]) -> torch.Tensor:
        """Embed formulas (texts or trees) over the vocabulary ``signals`` → (len(formulas), out_dim).

        Builds the batch with :func:`lvla.stl.graph.to_batch`; differentiable in the weights.
        """
        if len(signals) != self.cfg.n_signals:
            raise ValueError(f"the encoder was built for {self.cfg.n_signals} signals, got {list(signals)}")
        if not formulas:
            return torch.zeros(0, self.cfg.out_dim, device=self.output.weight.device)
        batch = to_batch(list(formulas), signals).to(self.output.weight.device)
        return self(batch)
