"""Flow matching: CFG batching, the Euler sampler, the loss."""

import torch

from animallift.model import flow as fm
from animallift.model.flow_unet import FlowUNet


def _net():
    torch.manual_seed(0)
    net = FlowUNet(4, 16, [8, 16], res_blocks=1, heads=2, time_dim=16, groups=4).eval()
    for p in net.parameters():  # zero-init output / attention would make every test trivial
        torch.nn.init.normal_(p, std=0.2)
    return net


def test_cfg_scale_one_equals_conditional_velocity():
    net = _net()
    z, t, ctx = torch.randn(2, 4, 8, 8), torch.rand(2), torch.randn(2, 5, 16)
    with torch.no_grad():
        cond = net(z, t, ctx)
        uncond = net(z, t, torch.zeros_like(ctx))
        # the batched 2B pass with s=1 must reproduce the conditional velocity
        out = net(torch.cat([z, z]), torch.cat([t, t]), torch.cat([ctx, torch.zeros_like(ctx)]))
        v1 = out[2:] + 1.0 * (out[:2] - out[2:])
        assert torch.allclose(v1, cond, atol=1e-5)
        assert torch.allclose(fm.guided_velocity(net, z, t, ctx, 1.0), cond, atol=1e-5)
        g3 = fm.guided_velocity(net, z, t, ctx, 3.0)
        assert torch.allclose(g3, uncond + 3.0 * (cond - uncond), atol=1e-4)
        assert not torch.allclose(cond, uncond, atol=1e-3)


def test_guided_velocity_runs_one_batched_pass():
    calls = []

    def net(z, t, ctx):
        calls.append(z.shape[0])
        return z * 0 + ctx.mean(dim=(1, 2)).view(-1, 1, 1, 1)

    ctx = torch.ones(3, 2, 4)
    v = fm.guided_velocity(net, torch.zeros(3, 1, 2, 2), torch.zeros(3), ctx, 3.0)
    assert calls == [6]
    assert torch.allclose(v, torch.full_like(v, 3.0))  # 0 + 3 * (1 - 0)


def test_euler_with_exact_velocity_reaches_target():
    g = torch.Generator().manual_seed(0)
    z0 = torch.randn(2, 3, 4, 4, generator=g)
    eps = torch.randn(2, 3, 4, 4, generator=g)
    # straight path: the exact velocity is the constant z0 - eps
    out = fm.euler_sample(lambda z, t: z0 - eps, eps, steps=50)
    assert torch.allclose(out, z0, atol=1e-5)
    # the marginal field toward a point target, v(z, t) = (z0 - z) / (1 - t), from any start
    out = fm.euler_sample(lambda z, t: (z0 - z) / (1 - t.view(-1, 1, 1, 1)), eps, steps=7)
    assert torch.allclose(out, z0, atol=1e-5)
    assert not torch.allclose(eps, z0, atol=1e-2)


def test_interpolation_and_target_convention():
    z0, eps = torch.full((1, 1, 1, 1), 2.0), torch.zeros(1, 1, 1, 1)
    assert float(fm.interpolate(z0, eps, torch.tensor([0.0]))) == 0.0   # t = 0: noise
    assert float(fm.interpolate(z0, eps, torch.tensor([1.0]))) == 2.0   # t = 1: data
    assert float(fm.interpolate(z0, eps, torch.tensor([0.25]))) == 0.5


def test_context_dropout_rate():
    g = torch.Generator().manual_seed(0)
    ctx = torch.ones(10000, 1, 1)
    dropped = (fm.drop_context(ctx, 0.1, g) == 0).float().mean()
    assert 0.09 < float(dropped) < 0.11
    assert torch.equal(fm.drop_context(ctx, 0.0, g), ctx)


def test_flow_loss_is_zero_for_the_oracle_and_weighted():
    z0 = torch.randn(2, 3, 4, 4)
    seen = {}

    def oracle(zt, t, ctx):  # recovers eps from z_t and t: v* = (z0 - zt) / (1 - t)
        seen["t"] = t
        return (z0 - zt) / (1 - t.view(-1, 1, 1, 1))

    w = torch.ones(1, 1, 4, 4)
    loss = fm.flow_matching_loss(oracle, z0, torch.zeros(2, 1, 1), w, generator=torch.Generator().manual_seed(0))
    assert float(loss) < 1e-8
    pred, tgt = torch.zeros(1, 1, 2, 1), torch.tensor([[[[1.0], [0.0]]]])
    w = torch.tensor([[[[3.0], [1.0]]]])
    assert abs(float(fm.weighted_mse(pred, tgt, w)) - 0.75) < 1e-6


def test_sampler_kv_cache_matches_uncached_sampling():
    net = _net()
    ctx = torch.randn(2, 5, 16)
    with torch.no_grad():
        cached = fm.sample(net, ctx, (4, 8, 8), steps=3, cfg_scale=3.0, seed=1)
        g = torch.Generator().manual_seed(1)
        noise = torch.randn((2, 4, 8, 8), generator=g)
        plain = fm.euler_sample(lambda z, t: fm.guided_velocity(net, z, t, ctx, 3.0), noise, 3)
    assert torch.allclose(cached, plain, atol=1e-5)
    assert not torch.allclose(cached, noise, atol=1e-3)


def _cond_net():
    torch.manual_seed(0)
    net = FlowUNet(4, 16, [8, 16], res_blocks=1, heads=2, time_dim=16, groups=4, cond_dim=6, scale_shift=True).eval()
    for p in net.parameters():
        torch.nn.init.normal_(p, std=0.2)
    return net


def test_the_conditioning_vector_reaches_the_velocity_and_cfg_zeroes_it():
    import pytest

    net = _cond_net()
    z, t, ctx = torch.randn(2, 4, 8, 8), torch.rand(2), torch.randn(2, 5, 16)
    c = torch.randn(2, 6)
    with torch.no_grad():
        v = net(z, t, ctx, cond=c)
        assert not torch.allclose(v, net(z, t, ctx, cond=c * 2.0), atol=1e-3)  # FiLM: the vector matters
        uncond = net(z, t, torch.zeros_like(ctx), cond=torch.zeros_like(c))
        g3 = fm.guided_velocity(net, z, t, ctx, 3.0, cond=c)
        assert torch.allclose(g3, uncond + 3.0 * (v - uncond), atol=1e-4)
        cached = fm.sample(net, ctx, (4, 8, 8), steps=2, cfg_scale=3.0, seed=1, cond=c)
        plain = fm.euler_sample(lambda zz, tt: fm.guided_velocity(net, zz, tt, ctx, 3.0, cond=c),
                                torch.randn((2, 4, 8, 8), generator=torch.Generator().manual_seed(1)), 2)
        assert torch.allclose(cached, plain, atol=1e-4)
    with pytest.raises(ValueError, match=r"\[B,6\]"):
        net(z, t, ctx)


def test_cfg_dropout_drops_context_and_vector_of_the_same_samples():
    ctx, cond = torch.ones(400, 2, 3), torch.ones(400, 5)
    c2, v2 = fm.drop_context(ctx, 0.3, torch.Generator().manual_seed(0), cond)
    kept_ctx, kept_vec = c2[:, 0, 0] > 0, v2[:, 0] > 0
    assert torch.equal(kept_ctx, kept_vec) and 0.6 < kept_ctx.float().mean() < 0.8


def test_adaptive_group_norm_scales_what_a_shift_cannot():
    from animallift.model.layers import ResBlock

    torch.manual_seed(0)
    block = ResBlock(8, 8, time_dim=4, groups=4, scale_shift=True)
    assert block.time.out_features == 16
    x = torch.randn(1, 8, 6, 6)
    a, b = block(x, torch.zeros(1, 4)), block(x, torch.ones(1, 4))
    assert not torch.allclose(a, b)


def test_the_joint_stage_leaves_a_descriptor_flow_to_train_texture():
    """`pipeline train` with flow.descriptor trains the heads and encoder; without descriptors in the batch the
    texture term is left out instead of failing (train-texture trains that flow); with them it is there."""
    from pathlib import Path

    from animallift.model import build_model, load_config
    from tests.model.model_fixtures import icosphere_template, make_batch

    cfg = load_config(Path(__file__).resolve().parents[2] / "configs" / "tiny.yaml")
    cfg.flow.descriptor = True
    torch.manual_seed(0)
    template = icosphere_template()
    m = build_model(cfg, template)
    batch = make_batch(cfg, template)
    without = m.losses(batch, "joint")
    assert "tex" not in without and torch.isfinite(without["total"])
    with_desc = m.losses({**batch, "coat_descriptor": torch.full((2, 35), 40.0)}, "joint")
    assert "tex" in with_desc and with_desc["total"] > without["total"]
