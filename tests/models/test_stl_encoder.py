"""The STL encoder E_STL and the auxiliary E_traj and g_ψ."""

from __future__ import annotations

import pytest
import torch

from lvla.models.stl_encoder import GCNLayer, STLEncoder, mean_pool
from lvla.models.trajectory_encoder import RobustnessHead, TrajectoryEncoder
from lvla.stl.graph import OPERATORS, feature_dim, graph_tensors, to_batch
from tests.defaults import encoder_config

SIGNALS = ("x", "y", "z")
K = len(OPERATORS)
FORMULAS = [
    "x >= 1.0",
    "eventually[0:53](z >= 0.96)",
    "(eventually[161:183](y >= 5.61)) and (eventually[13:121](x >= 4.3))",
    "(always[0:54](eventually[46:105](x <= 9.33))) or (eventually[39:89](z <= 0.85))",
    "(x >= 1.0) until[3:9] (not(y <= 2.0))",
]


@pytest.fixture(scope="module")
def encoder() -> STLEncoder:
    torch.manual_seed(0)
    return STLEncoder(encoder_config(width=32, layers=3, out_dim=16)).eval()


def test_a_gcn_layer_by_hand():
    # a root 0 with operands 1 and 2 (edges child -> parent); in-degrees with self loops d = (3, 1, 1)
    layer = GCNLayer(1)
    with torch.no_grad():
        layer.lin.weight.fill_(2.0)
        layer.bias.fill_(0.5)
    h = torch.tensor([[1.0], [2.0], [4.0]])
    out = layer(h, torch.tensor([[1, 2], [0, 0]]))
    root = 2 * 1 / 3 + 2 * 2 / 3**0.5 + 2 * 4 / 3**0.5 + 0.5  # its own message over d_0, each operand's over √(d_0 d_j)
    torch.testing.assert_close(out, torch.tensor([[root], [2 * 2 + 0.5], [2 * 4 + 0.5]]))


def test_a_gcn_layer_runs_under_bf16_autocast_near_its_fp32_values():
    # the policy's bf16 training (train.common.precision) feeds the layer bf16 activations
    layer, h, edges = GCNLayer(4), torch.randn(3, 4), torch.tensor([[1, 2], [0, 0]])
    with torch.autocast("cpu", dtype=torch.bfloat16):
        low = layer(h.bfloat16(), edges)
    torch.testing.assert_close(low.float(), layer(h, edges), atol=0.05, rtol=0.05)


def test_the_mean_pool_of_each_graph_by_hand():
    h = torch.tensor([[1.0, 0.0], [2.0, 2.0], [4.0, 1.0], [8.0, 3.0]])
    pooled = mean_pool(h, torch.tensor([0, 0, 1, 1]), num_graphs=3)  # graph 2 has no node: zeros
    torch.testing.assert_close(pooled, torch.tensor([[1.5, 1.0], [6.0, 2.0], [0.0, 0.0]]))


def test_output_shape_for_formulas_of_different_sizes(encoder: STLEncoder):
    sizes = [graph_tensors(f, SIGNALS)[0].shape[0] for f in FORMULAS]
    assert len(set(sizes)) >= 4
    out = encoder.encode(FORMULAS, SIGNALS)
    assert out.shape == (len(FORMULAS), 16) and out.dtype == torch.float32 and torch.isfinite(out).all()
    assert encoder(to_batch(FORMULAS, SIGNALS)).shape == (5, 16)
    assert encoder.encode([], SIGNALS).shape == (0, 16)


def test_embedding_does_not_depend_on_the_rest_of_the_batch(encoder: STLEncoder):
    alone = torch.cat([encoder.encode([f], SIGNALS) for f in FORMULAS])
    together = encoder.encode(FORMULAS, SIGNALS)
    shuffled = encoder.encode(FORMULAS[::-1] + FORMULAS[:2], SIGNALS)
    torch.testing.assert_close(together, alone, rtol=1e-5, atol=1e-6)
    torch.testing.assert_close(shuffled[:5], alone.flip(0), rtol=1e-5, atol=1e-6)


@pytest.mark.parametrize(
    "changed",
    [
        "(eventually[2:7](x >= 1.5)) and (not(z <= 0.5))",  # threshold
        "(eventually[2:40](x >= 1.0)) and (not(z <= 0.5))",  # upper temporal bound
        "(eventually[20:70](x >= 1.0)) and (not(z <= 0.5))",  # lower bound
        "(always[2:7](x >= 1.0)) and (not(z <= 0.5))",  # temporal operator
        "(eventually[2:7](x >= 1.0)) or (not(z <= 0.5))",  # Boolean operator
        "(eventually[2:7](x <= 1.0)) and (not(z <= 0.5))",  # comparison
        "(eventually[2:7](y >= 1.0)) and (not(z <= 0.5))",  # signal
    ],
)
def test_every_parameter_of_the_formula_changes_the_embedding(encoder: STLEncoder, changed: str):
    base, other = encoder.encode(["(eventually[2:7](x >= 1.0)) and (not(z <= 0.5))", changed], SIGNALS)
    assert (base - other).abs().max() > 1e-4


def test_a_one_step_bound_change_is_still_seen(encoder: STLEncoder):
    base, later = encoder.encode(["eventually[2:7](x >= 1.0)", "eventually[2:8](x >= 1.0)"], SIGNALS)
    assert (base - later).abs().max() > 1e-7  # recomputing one formula is exact, so any difference is signal


def test_normalisation_scales_bounds_and_thresholds_and_keeps_the_sentinel():
    enc = STLEncoder(encoder_config(time_scale=50.0, threshold_scale=2.0))
    x, _ = graph_tensors("eventually[0:100](z <= 3.0)", SIGNALS)
    out = enc.normalise(x)
    assert out[0, K : K + 2].tolist() == [0.0, 2.0]  # F[0:100] / 50
    assert out[1, K : K + 2].tolist() == [-1.0, -1.0]  # predicate: sentinel kept
    assert out[1, K + 5].item() == pytest.approx(1.5)  # threshold / 2
    assert out[0, K + 5].item() == 0.0
    torch.testing.assert_close(out[:, :K], x[:, :K])  # one-hot untouched
    torch.testing.assert_close(out[:, K + 2 : K + 5], x[:, K + 2 : K + 5])  # signal codes untouched
    assert (out[:, -1] == -1).all()
    with pytest.raises(ValueError, match="node features"):
        enc.normalise(torch.zeros(3, feature_dim(2)))


def test_gradients_reach_every_parameter():
    torch.manual_seed(1)
    enc = STLEncoder(encoder_config(width=16, layers=2, out_dim=8))
    traj = TrajectoryEncoder(width=16, out_dim=12)
    head = RobustnessHead(8, 12, width=32)
    z = enc.encode(FORMULAS, SIGNALS)
    r = head(z, traj(torch.rand(len(FORMULAS), 41, 3) * 5))
    assert r.shape == (len(FORMULAS),) and (r.abs() < 1).all()
    r.square().sum().backward()
    for module in (enc, traj, head):
        for name, p in module.named_parameters():
            assert p.grad is not None and p.grad.abs().sum() > 0, name


def test_trajectory_encoder_shapes_and_room_scale():
    torch.manual_seed(2)
    a = TrajectoryEncoder(width=8, out_dim=5, room_scale=10.0)
    b = TrajectoryEncoder(width=8, out_dim=5, room_scale=20.0)
    b.load_state_dict(a.state_dict())
    s = torch.rand(4, 301, 3) * 8
    assert a(s).shape == (4, 5)
    torch.testing.assert_close(a(s), b(2 * s))  # positions enter only through s / room_scale
    with pytest.raises(ValueError, match="states must have shape"):
        a(torch.zeros(4, 301, 2))


def test_vocabulary_size_is_checked(encoder: STLEncoder):
    with pytest.raises(ValueError, match="3 signals"):
        encoder.encode(["x >= 1.0"], ("x", "y"))
    with pytest.raises(ValueError, match="positive"):
        STLEncoder(encoder_config(layers=0))
