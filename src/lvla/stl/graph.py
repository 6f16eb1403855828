"""The syntax graph G_φ = (V_φ, E_φ) of the Logic Encoder, and many of them as one :class:`GraphBatch`.

One node per operator and per predicate (a predicate ``g ⋈ c`` is a single leaf), edges
directed from each operand to its parent (child → parent, as in TeLoGraF), nodes in
pre-order so node 0 is the root. Node features, in this column order:

    x_v = [κ_v (one-hot over OPERATORS), t_s, t_e, s_v (M entries of ±1), c_v, α_v]

* κ_v: operator type. The paper lists {And, Or, Not, F, G, ≤, ≥}; ``implies`` and
  ``until`` get columns of their own so every formula of the grammar has a graph.
* (t_s, t_e) = (a, b) in steps for temporal operators, the sentinel (-1, -1) otherwise.
* s_v: +1 at the predicate's signal, -1 elsewhere; all -1 for non-predicate nodes.
* c_v: the predicate threshold, 0 for non-predicate nodes.
* α_v: kept as the paper's bookkeeping field, always -1.

A batch stacks the graphs' nodes and offsets their edges, as torch-geometric's ``Batch`` lays them out
(``x``, ``edge_index``, ``batch``, ``num_graphs``); the encoder needs nothing more, and the library's import
(≈ 5 s here, most of it ``torch._dynamo``) fell on every stage and command that builds a policy.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import torch

from lvla.stl.parser import parse
from lvla.stl.syntax import Always, And, Eventually, Formula, Implies, Not, Or, Predicate, Until, children

OPERATORS: tuple[str, ...] = ("and", "or", "not", "implies", "eventually", "always", "until", "le", "ge")
_KIND = {
    And: "and",
    Or: "or",
    Not: "not",
    Implies: "implies",
    Eventually: "eventually",
    Always: "always",
    Until: "until",
}


def feature_dim(n_signals: int) -> int:
    """Width of a node feature vector for a vocabulary of ``n_signals`` signals."""
    return len(OPERATORS) + 2 + n_signals + 2


def node_features(node: Formula, signals: Sequence[str]) -> list[float]:
    """x_v for one node (see the module docstring for the layout)."""
    kind = ("ge" if node.op == ">=" else "le") if isinstance(node, Predicate) else _KIND[type(node)]
    onehot = [1.0 if kind == k else 0.0 for k in OPERATORS]
    bounds = [float(node.a), float(node.b)] if isinstance(node, Eventually | Always | Until) else [-1.0, -1.0]
    if isinstance(node, Predicate):
        if node.signal not in signals:
            raise ValueError(f"predicate signal {node.signal!r} is not in the vocabulary {list(signals)}")
        code = [1.0 if s == node.signal else -1.0 for s in signals]
        threshold = float(node.threshold)
    else:
        code, threshold = [-1.0] * len(signals), 0.0
    return onehot + bounds + code + [threshold, -1.0]


def graph_tensors(
    formula: Formula | str, signals: Sequence[str] = ("x", "y", "z")
) -> tuple[torch.Tensor, torch.Tensor]:
    """Node features (V, feature_dim) float32 and child → parent edge_index (2, V-1) int64."""
    tree = parse(formula, signals) if isinstance(formula, str) else formula
    feats: list[list[float]] = []
    edges: list[tuple[int, int]] = []
    stack: list[tuple[Formula, int]] = [(tree, -1)]
    while stack:  # pre-order, left operand first
        node, parent = stack.pop()
        index = len(feats)
        feats.append(node_features(node, signals))
        if parent >= 0:
            edges.append((index, parent))
        stack.extend((c, index) for c in reversed(children(node)))
    x = torch.tensor(feats, dtype=torch.float32)
    edge_index = torch.tensor(edges, dtype=torch.long).reshape(-1, 2).T.contiguous()
    return x, edge_index


Graph = tuple[torch.Tensor, torch.Tensor]  # (x, edge_index) of one formula, as graph_tensors returns it


@dataclass(frozen=True)
class GraphBatch:
    """Graphs side by side: node features ``x`` (V, feature_dim) of every graph in order, ``edge_index`` (2, E)
    into those rows, ``batch`` (V,) the graph of every node, and the number of graphs."""

    x: torch.Tensor
    edge_index: torch.Tensor
    batch: torch.Tensor
    num_graphs: int

    def to(self, device: torch.device | str) -> GraphBatch:
        return GraphBatch(self.x.to(device), self.edge_index.to(device), self.batch.to(device), self.num_graphs)


def batch_graphs(graphs: Sequence[Graph]) -> GraphBatch:
    """One batch of ``graphs``: each graph's edges offset by the nodes of the graphs before it."""
    sizes = [x.shape[0] for x, _ in graphs]
    offsets = torch.tensor([0, *sizes[:-1]], dtype=torch.long).cumsum(0) if graphs else torch.zeros(0)
    edges = [e + o for (_, e), o in zip(graphs, offsets.tolist(), strict=True)]
    return GraphBatch(
        torch.cat([x for x, _ in graphs]) if graphs else torch.zeros(0, 0),
        torch.cat(edges, dim=1) if edges else torch.zeros(2, 0, dtype=torch.long),
        torch.repeat_interleave(torch.arange(len(graphs)), torch.tensor(sizes, dtype=torch.long)),
        len(graphs),
    )


def to_batch(formulas: Sequence[Formula | str], signals: Sequence[str] = ("x", "y", "z")) -> GraphBatch:
    """Many formulas as one :class:`GraphBatch` (``batch`` maps nodes to formulas)."""
    return batch_graphs([graph_tensors(f, signals) for f in formulas])
