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
