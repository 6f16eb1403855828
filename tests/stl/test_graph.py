"""The syntax graph of the Logic Encoder."""

from __future__ import annotations

import torch

from lvla.stl.graph import OPERATORS, feature_dim, graph_tensors, node_features, to_batch
from lvla.stl.syntax import Predicate

K = len(OPERATORS)


def test_predicate_node_as_in_the_paper():
    """x >= 2 with vocabulary {x, y}: [≥, -1, -1, (1, -1), 2, -1]."""
    feats = node_features(Predicate("x", ">=", 2.0), ("x", "y"))
    onehot, rest = feats[:K], feats[K:]
    assert onehot[OPERATORS.index("ge")] == 1.0 and sum(onehot) == 1.0
    assert rest == [-1.0, -1.0, 1.0, -1.0, 2.0, -1.0]


def test_edges_go_child_to_parent_in_preorder():
    x, edges = graph_tensors("(eventually[2:7](x >= 1.0)) and (not(z <= 0.5))")
    assert x.shape == (5, feature_dim(3))
    # pre-order: 0 and, 1 F, 2 x>=1, 3 not, 4 z<=0.5
    assert edges.tolist() == [[1, 2, 3, 4], [0, 1, 0, 3]]
    kinds = [OPERATORS[int(i)] for i in x[:, :K].argmax(dim=1)]
    assert kinds == ["and", "eventually", "ge", "not", "le"]
    assert x[1, K : K + 2].tolist() == [2.0, 7.0]  # temporal bounds
    assert x[0, K : K + 2].tolist() == [-1.0, -1.0]  # sentinel
    assert x[4, K + 2 : K + 5].tolist() == [-1.0, -1.0, 1.0]  # signal code of z
    assert x[4, K + 5].item() == 0.5 and x[0, K + 5].item() == 0.0  # thresholds
    assert (x[:, -1] == -1).all()  # α


def test_until_has_bounds_and_two_children():
    x, edges = graph_tensors("(x >= 1.0) until[3:9] (y <= 2.0)")
    assert x[0, K : K + 2].tolist() == [3.0, 9.0]
    assert sorted(edges[0].tolist()) == [1, 2] and edges[1].tolist() == [0, 0]


def test_single_predicate_has_no_edges():
    x, edges = graph_tensors("x >= 1.0")
    assert x.shape[0] == 1 and edges.shape == (2, 0) and edges.dtype == torch.long


def test_a_batch_stacks_the_nodes_and_offsets_the_edges():
    batch = to_batch(["x >= 1.0", "eventually[0:3]((x >= 1.0) and (y <= 2.0))"])
    assert batch.num_graphs == 2
    assert batch.x.shape == (5, feature_dim(3))
    assert batch.batch.tolist() == [0, 1, 1, 1, 1]
    # the second graph's nodes are rows 1..4: "and" (2) -> "eventually" (1), its operands (3, 4) -> "and" (2)
    assert batch.edge_index.tolist() == [[2, 3, 4], [1, 2, 2]]
    assert torch.equal(batch.x[1:], graph_tensors("eventually[0:3]((x >= 1.0) and (y <= 2.0))")[0])
    moved = batch.to("cpu")
    assert moved.num_graphs == 2 and torch.equal(moved.edge_index, batch.edge_index)


def test_an_empty_batch_has_no_nodes_and_no_graphs():
    batch = to_batch([])
    assert batch.num_graphs == 0 and batch.batch.shape == (0,) and batch.edge_index.shape == (2, 0)
