"""Rectified-flow matching with classifier-free guidance, and the Euler / Heun / midpoint samplers.

Convention (paper): t ~ U(0,1), z_t = (1 - t) eps + t z0 (t = 0 is noise, t = 1 data), target v* = z0 - eps.
Sampling integrates dz/dt = v from t = 0 to 1 with `steps` Euler steps. With guidance s the velocity is
v = v_uncond + s (v_cond - v_uncond), the unconditional context being all zeros; the two passes run as ONE
batch of 2B through the network. A net may also take a conditioning vector ``cond`` [B,Dv] (FlowUNet with
cond_dim > 0: the coat descriptor); every function here passes it as ``net(..., cond=cond)`` when given, drops
it together with the context in CFG training and zeroes it in the unconditional branch.
"""

from __future__ import annotations

from typing import Callable

import torch

Velocity = Callable[[torch.Tensor, torch.Tensor, torch.Tensor], torch.Tensor]  # (z [B,...], t [B], ctx) -> v


def interpolate(z0: torch.Tensor, eps: torch.Tensor, t: torch.Tensor) -> torch.Tensor:
    """z_t = (1-t) eps + t z0, t [B] broadcast over the remaining dims."""
    tt = t.view(-1, *([1] * (z0.ndim - 1)))
    return (1.0 - tt) * eps + tt * z0


def drop_context(ctx: torch.Tensor, p: float, generator: torch.Generator | None = None,
                 cond: torch.Tensor | None = None):
    """Replace each sample's context [B,Lc,D] by zeros with probability p (CFG training). With ``cond``
    [B,Dv] the same samples lose it too, and (ctx, cond) is returned."""
    if p <= 0.0:
        return ctx if cond is None else (ctx, cond)
    keep = (torch.rand(ctx.shape[0], generator=generator, device=ctx.device) >= p).to(ctx.dtype)
    ctx = ctx * keep.view(-1, 1, 1)
    return ctx if cond is None else (ctx, cond * keep.to(cond.dtype).view(-1, 1))


def _call(net, z, t, ctx, cond, **kw):
    return net(z, t, ctx, **kw) if cond is None else net(z, t, ctx, cond=cond, **kw)


def flow_matching_loss(net: Velocity, z0: torch.Tensor, ctx: torch.Tensor, weight: torch.Tensor | None = None,
                       cfg_dropout: float = 0.0, generator: torch.Generator | None = None,
                       cond: torch.Tensor | None = None) -> torch.Tensor:
    """Weighted MSE between net(z_t, t, C') and v* = z0 - eps.

    z0 [B,C,h,w]; ctx [B,Lc,D]; weight [B or 1,1,h,w] per-position weights (e.g. 1 + (w_fg-1) * UV mask), the
    loss is sum(w (v - v*)^2) / (sum(w) C). C' is ctx with CFG dropout applied (to ``cond`` [B,Dv] as well)."""
    b = z0.shape[0]
    eps = torch.randn(z0.shape, generator=generator, device=z0.device, dtype=z0.dtype)
    t = torch.rand(b, generator=generator, device=z0.device, dtype=z0.dtype)
    if cond is None:
        v = net(interpolate(z0, eps, t), t, drop_context(ctx, cfg_dropout, generator))
    else:
        c, v_cond = drop_context(ctx, cfg_dropout, generator, cond)
        v = net(interpolate(z0, eps, t), t, c, cond=v_cond)
    return weighted_mse(v, z0 - eps, weight)


def weighted_mse(pred: torch.Tensor, target: torch.Tensor, weight: torch.Tensor | None) -> torch.Tensor:
    """sum(w (pred-target)^2) / (sum(w) * C) for [B,C,h,w] tensors; w [B|1,1,h,w] (None: plain mean)."""
    err = (pred - target).pow(2)
    if weight is None:
        return err.mean()
    w = weight.expand(pred.shape[0], 1, *pred.shape[2:])
    return (err * w).sum() / (w.sum() * pred.shape[1]).clamp_min(1e-8)


def guided_velocity(net: Velocity, z: torch.Tensor, t: torch.Tensor, ctx: torch.Tensor,
                    scale: float, cond: torch.Tensor | None = None) -> torch.Tensor:
    """v = v_uncond + s (v_cond - v_uncond), both passes in one batch of 2B (scale 1 -> plain conditional pass)."""
    if scale == 1.0:
        return _call(net, z, t, ctx, cond)
    cond2 = None if cond is None else torch.cat([cond, torch.zeros_like(cond)])
    return _combine(_call(net, torch.cat([z, z]), torch.cat([t, t]), torch.cat([ctx, torch.zeros_like(ctx)]),
                          cond2), scale)


def _combine(out: torch.Tensor, scale: float) -> torch.Tensor:
    v_cond, v_uncond = out.chunk(2)
    return v_uncond + scale * (v_cond - v_uncond)


def _sampler_velocity(net: Velocity, ctx: torch.Tensor, scale: float, cond: torch.Tensor | None = None):
    """(z, t) -> guided velocity for a fixed context; the batched context [C; 0] is built once and, for nets
    that support it (FlowUNet), its cross-attention K/V projections are cached for the whole sampling run."""
    kw = {"cache": {}} if getattr(net, "supports_kv_cache", False) else {}
    if scale == 1.0:
        return lambda z, t: _call(net, z, t, ctx, cond, **kw)
    ctx2 = torch.cat([ctx, torch.zeros_like(ctx)])
    cond2 = None if cond is None else torch.cat([cond, torch.zeros_like(cond)])
    return lambda z, t: _combine(_call(net, torch.cat([z, z]), torch.cat([t, t]), ctx2, cond2, **kw), scale)


@torch.no_grad()
def euler_sample(velocity: Callable[[torch.Tensor, torch.Tensor], torch.Tensor], noise: torch.Tensor,
                 steps: int = 50) -> torch.Tensor:
    """Integrate dz/dt = velocity(z, t) from t = 0 (z = noise) to t = 1 with uniform Euler steps -> z at t = 1."""
    z = noise
    dt = 1.0 / steps
    for i in range(steps):
        t = torch.full((z.shape[0],), i * dt, device=z.device, dtype=z.dtype)
        z = z + dt * velocity(z, t)
    return z


@torch.no_grad()
def heun_sample(velocity: Callable[[torch.Tensor, torch.Tensor], torch.Tensor], noise: torch.Tensor,
                steps: int = 25) -> torch.Tensor:
    """Heun's method (explicit trapezoid, 2nd order) on uniform steps: 2 velocity evaluations per step."""
    z = noise
    dt = 1.0 / steps
    for i in range(steps):
        t0 = torch.full((z.shape[0],), i * dt, device=z.device, dtype=z.dtype)
        v0 = velocity(z, t0)
        v1 = velocity(z + dt * v0, t0 + dt)
        z = z + (0.5 * dt) * (v0 + v1)
    return z


@torch.no_grad()
def midpoint_sample(velocity: Callable[[torch.Tensor, torch.Tensor], torch.Tensor], noise: torch.Tensor,
                    steps: int = 25) -> torch.Tensor:
    """The explicit midpoint method (2nd order) on uniform steps: 2 velocity evaluations per step."""
    z = noise
    dt = 1.0 / steps
    for i in range(steps):
        t0 = torch.full((z.shape[0],), i * dt, device=z.device, dtype=z.dtype)
        v0 = velocity(z, t0)
        z = z + dt * velocity(z + (0.5 * dt) * v0, t0 + 0.5 * dt)
    return z


SAMPLERS = {"euler": euler_sample, "heun": heun_sample, "midpoint": midpoint_sample}


def sample(net: Velocity, ctx: torch.Tensor, shape: tuple[int, ...], steps: int = 50, cfg_scale: float = 3.0,
           seed: int = 0, sampler: str = "euler", cond: torch.Tensor | None = None) -> torch.Tensor:
    """Draw z [B,*shape] for contexts ctx [B,Lc,D] (and conditioning vectors cond [B,Dv]): noise from
    torch.Generator(seed) (same seed -> same bytes on one machine), then `steps` steps of the guided velocity
    with ``sampler`` (a SAMPLERS name; heun and midpoint evaluate the network twice per step)."""
    if sampler not in SAMPLERS:
        raise ValueError(f"unknown sampler {sampler!r}; choose one of {', '.join(SAMPLERS)}")
    g = torch.Generator(device="cpu").manual_seed(int(seed))
    noise = torch.randn((ctx.shape[0], *shape), generator=g).to(device=ctx.device, dtype=ctx.dtype)
    return SAMPLERS[sampler](_sampler_velocity(net, ctx, cfg_scale, cond), noise, steps)
