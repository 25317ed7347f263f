"""Shapes of every module at the tiny config; zero-initialised geometry head; color statistics."""

import torch

from animallift.model import build_model
from animallift.model.color import ColorEncoder, color_statistics
from animallift.model.encoders import EncoderOutput

from model_fixtures import make_batch


def test_every_output_shape_at_tiny(tiny_cfg, template):
    m = build_model(tiny_cfg, template).eval()
    b, n = 2, len(template.vertices)
    imgs = torch.rand(b, 3, 64, 64)
    with torch.no_grad():
        enc = m.encode(imgs)
        assert isinstance(enc, EncoderOutput)
        assert enc.tokens.shape == (b, 4, 32)
        assert enc.intermediate.shape == (b, 8, 32)
        assert enc.color.shape == (b, 1, 32)
        assert enc.context().shape == (b, 1 + 8 + 4, 32)
        assert m.predict_geometry(enc).shape == (b, n, 3)
        off, dens = m.predict_fur(enc)
        assert off.shape == (b, 16, 16, 3, 3) and dens.shape == (b, 16, 16)
        assert (dens >= 0).all()
        z = m.sample_texture_latent(enc, steps=3, cfg_scale=3.0, seed=0)
        assert z.shape == (b, 4, 8, 8)
        tex = m.decode_texture(z)
        assert tex.shape == (b, 3, 32, 32) and tex.min() >= 0 and tex.max() <= 1
        assert m.encode_texture(torch.rand(b, 3, 32, 32)).shape == (b, 4, 8, 8)
        v = m.flow(z, torch.rand(b), enc.context())
        assert v.shape == z.shape


def test_zero_init_geometry_head_outputs_mean_template(tiny_cfg, template):
    m = build_model(tiny_cfg, template).eval()
    with torch.no_grad():
        v = m.predict_geometry(m.encode(torch.rand(3, 3, 64, 64)))
    expect = torch.as_tensor(template.vertices)[None].expand(3, -1, -1)
    assert torch.equal(v, expect)
    # but the head is trainable: one gradient step moves it
    batch = make_batch(tiny_cfg, template)
    m.train()
    m.losses(batch, "joint")["total"].backward()
    assert m.geometry.mlp[-1].weight.grad.abs().sum() > 0


def test_texture_sampling_is_seeded(tiny_cfg, template):
    m = build_model(tiny_cfg, template).eval()
    # give the flow non-zero output so the test can fail
    torch.nn.init.normal_(m.flow.conv_out.weight, std=0.1)
    enc = m.encode(torch.rand(1, 3, 64, 64))
    a = m.sample_texture_latent(enc, steps=3, seed=7)
    b = m.sample_texture_latent(enc, steps=3, seed=7)
    c = m.sample_texture_latent(enc, steps=3, seed=8)
    assert torch.equal(a, b) and not torch.equal(a, c)


def test_color_statistics_are_differentiable_histograms():
    img = torch.rand(2, 3, 16, 16, requires_grad=True)
    f = color_statistics(img, bins=16)
    assert f.shape == (2, 3 * (16 + 2 + 5))
    hist = f.view(2, 3, -1)[:, :, :16]
    # triangular kernels: interior mass sums to 1; the half-kernels at the borders lose a little
    assert torch.allclose(hist.sum(-1), torch.ones(2, 3), atol=0.07)
    f.sum().backward()
    assert img.grad.abs().sum() > 0
    red = torch.zeros(1, 3, 8, 8)
    red[:, 0] = 1.0
    s = color_statistics(red).view(1, 3, -1)
    assert s[0, 0, 16] == 1.0 and s[0, 1, 16] == 0.0  # channel means
    assert ColorEncoder(32)(torch.rand(2, 3, 200, 200)).shape == (2, 1, 32)


def test_color_ablation_drops_the_token(tiny_cfg, template):
    tiny_cfg.color.enabled = False
    m = build_model(tiny_cfg, template)
    enc = m.encode(torch.rand(1, 3, 64, 64))
    assert enc.color is None and enc.context().shape[1] == 8 + 4
