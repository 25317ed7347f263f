"""Loss terms and the ablation switches."""

import numpy as np
import pytest
import torch

from animallift.errors import AnimalLiftError
from animallift.model import build_model
from animallift.model.losses import MeshTopology, ae_loss, fur_loss, mesh_loss, unique_edges, uv_weight

from model_fixtures import make_batch


def test_edges_and_laplacian_on_a_square():
    faces = np.array([[0, 1, 2], [0, 2, 3]])
    topo = MeshTopology(faces, 4)
    assert topo.edges.tolist() == [[0, 1], [0, 2], [0, 3], [1, 2], [2, 3]]
    v = torch.tensor([[[0.0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0]]])
    assert torch.allclose(topo.edge_lengths(v), torch.tensor([[1.0, 2 ** 0.5, 1, 1, 1]]))
    lap = topo.laplacian(v)
    # vertex 1's neighbours are 0 and 2 -> mean (0.5, 0.5, 0); vertex 0's are 1, 2, 3 -> (2/3, 2/3, 0)
    assert torch.allclose(lap[0, 1], torch.tensor([0.5, -0.5, 0.0]))
    assert torch.allclose(lap[0, 0], torch.tensor([-2 / 3, -2 / 3, 0.0]))
    assert len(unique_edges(faces)) == 5


def test_mesh_loss_terms(template):
    topo = MeshTopology(template.faces, len(template.vertices))
    tpl = torch.as_tensor(template.vertices)
    target = tpl[None] * 1.1
    out = mesh_loss(tpl[None].clone(), target, torch.zeros(1, len(tpl), 3), tpl, topo, 1.0, 1.0, 1.0)
    assert float(out["lap"]) == 0.0 and float(out["reg"]) == 0.0
    assert float(out["vert"]) > 0 and float(out["edge"]) > 0
    assert torch.allclose(out["mesh"], out["vert"] + out["edge"])
    perfect = mesh_loss(target, target, target - tpl[None], tpl, topo, 1.0, 1.0, 1.0)
    assert float(perfect["vert"]) == 0.0 and float(perfect["edge"]) == 0.0 and float(perfect["lap"]) > 0
    noreg = mesh_loss(target, target, target - tpl[None], tpl, topo, 1.0, 1.0, 1.0, regularise=False)
    assert set(noreg) == {"vert", "mesh"}


def test_fur_loss_weights_foreground():
    mask = torch.tensor([[[True, False]]])
    zero = torch.zeros(1, 1, 2, 1, 3)
    err = zero.clone()
    err[0, 0, 0, 0, 0] = 0.01  # 1 cm on the foreground cell
    out = fur_loss(err, torch.zeros(1, 1, 2), zero, torch.zeros(1, 1, 2), mask, fg_weight=2.0, unit_m=0.01)
    assert abs(float(out["fur_offsets"]) - 2.0 / 3.0) < 1e-6  # (2 * 1 + 1 * 0) / (2 + 1)
    err2 = zero.clone()
    err2[0, 0, 1, 0, 0] = 0.01  # same error on the background cell weighs half
    out2 = fur_loss(err2, torch.zeros(1, 1, 2), zero, torch.zeros(1, 1, 2), mask, fg_weight=2.0, unit_m=0.01)
    assert abs(float(out2["fur_offsets"]) - 1.0 / 3.0) < 1e-6
    out3 = fur_loss(zero, torch.ones(1, 1, 2), zero, torch.zeros(1, 1, 2), mask)
    assert float(out3["fur_density"]) == 1.0


def test_ae_loss_upweights_uv_foreground():
    tex = torch.zeros(1, 3, 2, 2)
    rec = torch.zeros(1, 3, 2, 2)
    rec[..., 0, 0] = 1.0
    mask = torch.tensor([[[[True, False], [False, False]]]])
    out = ae_loss(rec, tex, torch.ones(1, 2, 1, 1), mask, fg_weight=4.0, latent_l2=0.5)
    assert abs(float(out["ae_recon"]) - 4.0 / 7.0) < 1e-6  # (4 * 1) / (4 + 3)
    assert abs(float(out["ae"]) - (4.0 / 7.0 + 0.5)) < 1e-6
    w = uv_weight(torch.ones(1, 1, 8, 8, dtype=torch.bool), 2, 2.0)
    assert w.shape == (1, 1, 2, 2) and torch.all(w == 2.0)


def test_joint_loss_keys_and_total(tiny_cfg, template):
    m = build_model(tiny_cfg, template)
    out = m.losses(make_batch(tiny_cfg, template), "joint", generator=torch.Generator().manual_seed(0))
    for k in ("vert", "edge", "lap", "reg", "mesh", "fur_offsets", "fur_density", "fur", "tex", "total"):
        assert k in out and out[k].ndim == 0 and torch.isfinite(out[k])
    assert torch.allclose(out["total"], 10 * out["mesh"] + out["fur"] + out["tex"])
    with pytest.raises(AnimalLiftError, match="unknown training phase"):
        m.losses({}, "heads")


def test_ae_stage_trains_only_the_autoencoder(tiny_cfg, template):
    m = build_model(tiny_cfg, template)
    groups = m.param_groups("ae", 1e-3)
    assert [g["name"] for g in groups] == ["ae"]
    out = m.losses(make_batch(tiny_cfg, template), "ae")
    out["total"].backward()
    assert all(p.grad is None for p in m.flow.parameters())
    groups = m.param_groups("joint", 1e-3)
    assert {g["name"]: g["lr"] for g in groups} == {"heads": 1e-3, "encoder_backbone": pytest.approx(1e-4)}
    assert not any(p.requires_grad for p in m.ae.parameters())


ABLATIONS = {
    "no_fur": lambda c: setattr(c.fur, "enabled", False),
    "regression": lambda c: setattr(c.flow, "mode", "regression"),
    "no_cfg": lambda c: setattr(c.flow, "cfg_dropout", 0.0),
    "no_color": lambda c: setattr(c.color, "enabled", False),
    "no_geo_reg": lambda c: setattr(c.loss, "geometric_regularisation", False),
    "fur_flow": lambda c: setattr(c.fur, "flow_matching", True),
}


@pytest.mark.parametrize("name", sorted(ABLATIONS))
def test_ablation_switches(tiny_cfg, template, name):
    ABLATIONS[name](tiny_cfg)
    m = build_model(tiny_cfg, template)
    batch = make_batch(tiny_cfg, template)
    out = m.losses(batch, "joint")
    out["total"].backward()
    assert torch.isfinite(out["total"])
    m.eval()
    if name == "no_fur":
        assert "fur" not in out and m.fur is None
        with pytest.raises(AnimalLiftError, match="no fur head"):
            m.predict_fur(m.encode(batch["image"]))
        assert "fur_offsets" not in m.predict(batch["image"], steps=2)
        return
    pred = m.predict(batch["image"], steps=2)
    assert pred["texture"].shape == (2, 3, 32, 32)
    if name == "no_geo_reg":
        assert "edge" not in out and torch.allclose(out["mesh"], out["vert"])
    if name == "fur_flow":
        assert "fur_flow" in out and m.fur is None
        assert pred["fur_offsets"].shape == (2, 16, 16, 3, 3) and (pred["fur_density"] >= 0).all()
    if name == "no_color":
        assert m.color is None
