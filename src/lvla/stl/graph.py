"""The syntax graph G_φ = (V_φ, E_φ) of the Logic Encoder, as torch-geometric data.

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
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import torch

from lvla.stl.parser import parse
from lvla.stl.syntax import Always, And, Eventually, Formula, Implies, Not, Or, Predicate, Until, children

if TYPE_CHECKING:
    from torch_geometric.data import Batch, Data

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


def to_data(formula: Formula | str, signals: Sequence[str] = ("x", "y", "z")) -> Data:
    """A ``torch_geometric.data.Data`` with ``x`` and ``edge_index``."""
    from torch_geometric.data import Data

    x, edge_index = graph_tensors(formula, signals)
    return Data(x=x, edge_index=edge_index, num_nodes=x.shape[0])


def to_batch(formulas: Sequence[Formula | str], signals: Sequence[str] = ("x", "y", "z")) -> Batch:
    """Many formulas as one ``torch_geometric.data.Batch`` (``batch`` maps nodes to formulas)."""
    from torch_geometric.data import Batch

    return Batch.from_data_list([to_data(f, signals) for f in formulas])
