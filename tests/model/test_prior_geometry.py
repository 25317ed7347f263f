"""The prior-first geometry head: untrained it is the confidence rule; it learns; it round-trips to disk."""
import numpy as np
import pytest
import torch

from animallift.model.prior_geometry import (PriorGeometryConfig, PriorGeometryHead, load_prior_head,
                                  scale_free_vertices)

K, D = 5, 8


def _inputs(b, rng, confidence=None):
    p = rng.dirichlet(np.ones(6), b)
    c = rng.uniform(0.1, 0.9, (b, 1)) if confidence is None else np.full((b, 1), confidence)
    x = {"pooled": rng.normal(size=(b, D)), "head_probs": p, "head_coeffs": rng.normal(size=(b, K)),
         "rec_probs": p, "confidence": c, "animal_mass": np.ones((b, 1)), "breed_coeffs": rng.normal(size=(b, K))}
    return {k: torch.tensor(v, dtype=torch.float32) for k, v in x.items()}


def test_untrained_head_is_the_confidence_rule():
    torch.manual_seed(0)
    head = PriorGeometryHead(PriorGeometryConfig(feature_dim=D, keys=K)).eval()
    head.set_coefficient_stats(torch.randn(K), torch.rand(K) + 0.5, torch.tensor([1., 1., 0., 1., 1.]))
    x = _inputs(7, np.random.default_rng(0))
    out, gate = head(x)
    c = x["confidence"]
    assert torch.allclose(gate, c, atol=1e-5)
    assert torch.allclose(out, c * x["breed_coeffs"] + (1 - c) * x["head_coeffs"], atol=1e-5)


def test_recognizer_only_head_ignores_the_v1_head():
    torch.manual_seed(0)
    head = PriorGeometryHead(PriorGeometryConfig(feature_dim=D, keys=K, use_feature=False, use_head=False)).eval()
    mean = torch.randn(K)
    head.set_coefficient_stats(mean, torch.rand(K) + 0.5, torch.ones(K))
    with torch.no_grad():  # a trained-looking trunk, so the inputs reach the output
        for m in head.modules():
            if isinstance(m, torch.nn.Linear):
                m.weight.normal_(0, 0.3)
    x = _inputs(4, np.random.default_rng(2))
    other = dict(x, head_probs=torch.rand(4, 6), head_coeffs=torch.randn(4, K), pooled=torch.randn(4, D))
    assert torch.equal(head(x)[0], head(other)[0])
    assert not torch.equal(head(x)[0], head(dict(x, breed_coeffs=torch.randn(4, K)))[0])
    # untrained, the gate is the confidence and the v1 shape is the training mean: c · breed + (1 − c) · mean
    fresh = PriorGeometryHead(PriorGeometryConfig(feature_dim=D, keys=K, use_head=False)).eval()
    fresh.set_coefficient_stats(mean, torch.ones(K), torch.ones(K))
    c = x["confidence"]
    assert torch.allclose(fresh(x)[0], c * x["breed_coeffs"] + (1 - c) * mean, atol=1e-5)


def test_head_learns_to_ignore_a_wrong_prior_and_round_trips(tmp_path):
    torch.manual_seed(0)
    rng = np.random.default_rng(1)
    head = PriorGeometryHead(PriorGeometryConfig(feature_dim=D, keys=K, dropout=0.0, feature_dropout=0.0))
    head.set_coefficient_stats(torch.zeros(K), torch.ones(K), torch.ones(K))
    x = _inputs(256, rng, confidence=0.9)
    target = x["head_coeffs"]  # the sure prior is always wrong here: the head must learn to drop it
    opt = torch.optim.Adam(head.parameters(), lr=1e-2)
    first = None
    for _ in range(300):
        loss = (head(x)[0] - target).abs().mean()
        first = first if first is not None else loss.item()
        opt.zero_grad()
        loss.backward()
        opt.step()
    assert loss.item() < 0.2 * first
    assert head(x)[1].mean().item() < 0.5  # the gate closed on the breed prior
    from animallift.train.prior_geometry import save_prior_head

    save_prior_head(head.eval(), tmp_path / "final")
    again = load_prior_head(tmp_path / "final")
    assert torch.equal(again(x)[0], head(x)[0])


def test_a_bad_head_folder_is_one_clear_error(tmp_path):
    from animallift.errors import InputError
    from animallift.train.prior_geometry import save_prior_head

    with pytest.raises(InputError, match="no config.json"):
        load_prior_head(tmp_path / "missing")
    head = PriorGeometryHead(PriorGeometryConfig(feature_dim=D, keys=K))
    save_prior_head(head, tmp_path / "ok")
    with pytest.raises(InputError, match="predicts 5 shape coefficients but the template has 29"):
        load_prior_head(tmp_path / "ok", keys=29)
    (tmp_path / "ok" / "model.safetensors").write_bytes(b"not a safetensors file")
    with pytest.raises(InputError, match="cannot be loaded") as err:
        load_prior_head(tmp_path / "ok")
    assert "\n" not in str(err.value)


def test_scale_free_vertices_ignore_size():
    from animallift.canon.template import load_template

    t = load_template()
    mean = torch.from_numpy(t.vertices.astype(np.float32))
    dirs = torch.from_numpy(t.shape_dirs.astype(np.float32))
    c = torch.zeros(2, len(t.shape_key_names))
    c[0, 0] = 0.5
    c[1, 0] = 0.5
    c[1, -1] = 0.7  # bigger, same proportions
    v = scale_free_vertices(c, mean, dirs)
    assert torch.allclose(v[0], v[1], atol=1e-5)
    span = v.amax(1) - v.amin(1)
    assert torch.allclose(span.amax(-1), torch.ones(2), atol=1e-5)
    ref, _ = t.shape(c[0].numpy().astype(np.float64))
    r = torch.from_numpy(ref)
    r = (r - (r.amin(0) + r.amax(0)) / 2) / (r.amax(0) - r.amin(0)).max()
    assert torch.allclose(v[0], r, atol=1e-4)


def test_geometry_head_pools_a_photo_once_at_inference():
    from animallift.model.geometry_head import GeometryHead

    torch.manual_seed(0)
    head = GeometryHead(dim=12, mean_vertices=torch.zeros(5, 3), blocks=1, heads=2, score_hidden=8, hidden=16,
                        species=3)
    runs = []
    head.blocks[0].register_forward_hook(lambda *a: runs.append(1))
    tokens = torch.randn(1, 4, 12)
    head.eval()
    with torch.inference_mode():
        a = head.offsets_and_logits(tokens)
        b = head.offsets_and_logits(tokens, torch.tensor([[1.0, 0.0, 0.0]]))
        assert len(runs) == 1 and torch.equal(a[1], b[1])
        head.pooled(tokens.clone())  # another tensor: pooled again
        assert len(runs) == 2
    t2 = torch.randn(1, 4, 12)
    with torch.no_grad():
        h = head.pooled(t2)
        t2.mul_(2.0)  # changed in place: not the same input any more
        assert not torch.equal(head.pooled(t2), h) and len(runs) == 4
    head.train()
    head.pooled(t2)
    head.pooled(t2)  # training: never cached
    assert len(runs) == 6
