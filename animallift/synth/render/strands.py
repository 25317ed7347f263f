"""Explicit hair strands drawn as anti-aliased ribbons, depth-tested against the mesh and alpha-composited.

Pipeline: project the polylines → sample each segment every ≤ `step_px` pixels (ribbons wider than a pixel get
several lateral samples) → drop samples outside the image or behind the mesh depth buffer → sort fragments by
(pixel, depth) with one int64 key → front-to-back compositing via a segmented cumulative log-transmittance →
shade only fragments that still contribute (Kajiya–Kay, `shading.shade_hair`) → scatter into the image.

Coverage model: a sample of a ribbon of on-screen width w (≤ 1 px after lateral splitting) standing for ds px of
strand length has alpha 1 − (1 − w)^ds, so a strand crossing a pixel covers ≈ w of it whatever the sampling step.
Strands thinner than `min_width_px` are widened to it and made proportionally transparent (no aliasing
"dotted lines" at low resolution). Run at 2× supersampling and box-downsample for anti-aliasing.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import torch

from .camera import Camera
from .shading import HairShading, Lighting, shade_hair


@dataclass(frozen=True)
class StrandRaster:
    """Strand rasterisation settings (pixels are those of the image being rendered, i.e. supersampled)."""

    step_px: float = 0.5
    """maximum spacing of samples along a segment"""
    min_width_px: float = 0.6
    max_lateral: int = 4
    """maximum number of lateral samples for wide ribbons"""
    depth_bias: float = 0.004
    """metres: a strand fragment this far behind the mesh surface is still drawn (roots sit on the surface)"""
    opacity: float = 1.0
    chunk_strands: int = 8192
    """strands processed at once while generating fragments (bounds memory)"""
    chunk_fragments: int = 1 << 20
    """fragments shaded at once"""
    min_weight: float = 1e-3
    """fragments whose compositing weight is below this are not shaded (hidden deep inside the coat)"""


def _per_point(a: torch.Tensor, m: int, p: int, channels: int) -> torch.Tensor:
    """Broadcast a per-strand [M] / [M,C] or per-point [M,P] / [M,P,C] attribute to [M,P,C]."""
    a = a.to(torch.float32)
    if channels == 1 and a.dim() in (1, 2) and a.shape[0] == m and (a.dim() == 1 or a.shape[1] == p):
        a = a[..., None]
    if a.dim() == 2:
        a = a[:, None, :].expand(m, p, channels)
    return a.reshape(m, p, channels)


def render_strands(points: torch.Tensor, colors: torch.Tensor, widths: torch.Tensor, root_normals: torch.Tensor,
                   camera: Camera, res: int, mesh_depth: torch.Tensor, light: Lighting, point_vis: torch.Tensor,
                   hair: HairShading = HairShading(), cfg: StrandRaster = StrandRaster()):
    """Draw strands over an image.

    points: float [M,P,3] canonical frame, metres (point 0 = root). colors: linear RGB [M,3] or [M,P,3].
    widths: metres, [M] or [M,P]. root_normals: unit surface normals at the roots [M,3].
    mesh_depth: float32 [res,res] camera depth of the mesh (inf where empty). point_vis: key-light visibility
    of every strand point [M,P] in [0,1].
    Returns (premultiplied linear RGB float32 [res,res,3], transmittance float32 [res,res]); the final pixel is
    rgb + transmittance × (what lies behind the hair).
    """
    m, p = points.shape[:2]
    n_pix = res * res
    out_rgb = torch.zeros((n_pix, 3), dtype=torch.float32)
    if m == 0 or p < 2:
        return out_rgb.view(res, res, 3), torch.ones((res, res))
    pts = points.to(torch.float32)
    col = _per_point(colors, m, p, 3)
    wid = _per_point(widths, m, p, 1)[..., 0]
    eye = torch.tensor(camera.eye, dtype=torch.float32)
    rot = torch.tensor(camera.rotation(), dtype=torch.float32)
    f = camera.focal_px(res)
    pc = (pts - eye) @ rot.T
    z = pc[..., 2]
    xy = f * pc[..., :2] / z.clamp(min=1e-6)[..., None] + 0.5 * res
    wpx = wid * f / z.clamp(min=1e-6)
    depth_flat = mesh_depth.reshape(-1)

    recs = [_fragments(xy[s:s + cfg.chunk_strands], z[s:s + cfg.chunk_strands], wpx[s:s + cfg.chunk_strands],
                       s, res, depth_flat, cfg) for s in range(0, m, cfg.chunk_strands)]
    pix = torch.cat([r[0] for r in recs])
    zs = torch.cat([r[1] for r in recs])
    seg = torch.cat([r[2] for r in recs])
    tt = torch.cat([r[3] for r in recs])
    alpha = torch.cat([r[4] for r in recs])
    del recs
    if pix.numel() == 0:
        return out_rgb.view(res, res, 3), torch.ones((res, res))

    # Sort by (pixel, depth): positive float32 depths order like their int32 bit patterns.
    key = (pix << 32) | zs.view(torch.int32).to(torch.int64)
    order = torch.from_numpy(np.argsort(key.numpy()))  # numpy's introsort beats torch.sort on CPU here
    pix, seg, tt, alpha = pix[order], seg[order], tt[order], alpha[order]
    del order, zs, key

    # Segmented exclusive cumulative log-transmittance (float64: long sums over the whole buffer).
    log1m = torch.log1p(-alpha.clamp(max=0.999)).to(torch.float64)
    excl = torch.cumsum(log1m, 0) - log1m
    idx = torch.arange(pix.numel())
    is_start = torch.ones_like(pix, dtype=torch.bool)
    is_start[1:] = pix[1:] != pix[:-1]
    start = torch.cummax(torch.where(is_start, idx, torch.zeros_like(idx)), 0).values
    t_before = torch.exp(excl - excl[start]).to(torch.float32)
    weight = t_before * alpha
    is_end = torch.ones_like(is_start)
    is_end[:-1] = is_start[1:]
    trans = torch.ones(n_pix, dtype=torch.float32)
    trans[pix[is_end]] = t_before[is_end] * (1 - alpha[is_end])

    keep = torch.nonzero(weight > cfg.min_weight).squeeze(1)
    pix, seg, tt, weight = pix[keep], seg[keep], tt[keep], weight[keep]
    normals = root_normals.to(torch.float32)
    for s in range(0, pix.numel(), cfg.chunk_fragments):
        sl = slice(s, s + cfg.chunk_fragments)
        rgb = _shade(pts, col, normals, point_vis, eye, seg[sl], tt[sl], p, light, hair)
        out_rgb.index_add_(0, pix[sl], rgb * weight[sl, None])
    return out_rgb.view(res, res, 3), trans.view(res, res)


def _fragments(xy, z, wpx, strand_offset, res, depth_flat, cfg: StrandRaster):
    """Fragments of a chunk of strands: (pixel int64, depth f32, global segment id int64, t f32, alpha f32)."""
    m, p = z.shape
    a_xy, b_xy = xy[:, :-1].reshape(-1, 2), xy[:, 1:].reshape(-1, 2)
    a_iz, b_iz = 1.0 / z[:, :-1].reshape(-1), 1.0 / z[:, 1:].reshape(-1)
    a_w, b_w = wpx[:, :-1].reshape(-1), wpx[:, 1:].reshape(-1)
    valid = (z[:, :-1] > 1e-3).reshape(-1) & (z[:, 1:] > 1e-3).reshape(-1)
    d = b_xy - a_xy
    length = d.norm(dim=1)
    n = torch.ceil(length / cfg.step_px).clamp(1, 512).to(torch.int64)
    n = torch.where(valid, n, torch.zeros_like(n))
    sid = torch.repeat_interleave(torch.arange(n.numel()), n)
    k = torch.arange(sid.numel()) - (torch.cumsum(n, 0) - n)[sid]
    t = (k.to(torch.float32) + 0.5) / n[sid].to(torch.float32)
    tc = t[:, None]
    sxy = a_xy[sid] * (1 - tc) + b_xy[sid] * tc
    sz = 1.0 / (a_iz[sid] * (1 - t) + b_iz[sid] * t)  # 1/z is affine in screen space
    w = a_w[sid] * (1 - t) + b_w[sid] * t
    ds = (length / n.clamp(min=1).to(torch.float32))[sid].clamp(max=1.0)  # px of strand per sample
    w_eff = w.clamp(min=cfg.min_width_px)
    fade = (w / w_eff) * cfg.opacity
    # Ribbon cross-section measured along the pixel axis closest to the screen-space normal ("dominant axis"):
    # lateral samples step by whole pixels along it, so they never collide in one pixel, and each covers a
    # fraction w_lat of its pixel. A strand advances n_major px along the other axis per px of length.
    perp = torch.stack([-d[:, 1], d[:, 0]], 1) / length.clamp(min=1e-6)[:, None]
    n_major = perp.abs().max(dim=1).values.clamp(min=0.7071)[sid]
    cross = w_eff / n_major
    lat = torch.ceil(cross - 1e-4).clamp(1, cfg.max_lateral).to(torch.int64)
    w_lat = (cross / lat).clamp(max=0.999)
    ds_eff = ds * n_major
    if int(lat.max()) > 1:  # ribbons wider than a pixel
        axis = (perp[:, 1].abs() > perp[:, 0].abs()).to(torch.int64)[sid]  # 0: step in x, 1: step in y
        rep = torch.repeat_interleave(torch.arange(sid.numel()), lat)
        j = torch.arange(rep.numel()) - (torch.cumsum(lat, 0) - lat)[rep]
        off = j.to(torch.float32) - 0.5 * (lat[rep] - 1).to(torch.float32)
        sxy = sxy[rep].clone()
        sxy[torch.arange(rep.numel()), axis[rep]] += off
        sid, t, sz, ds_eff, fade, w_lat = sid[rep], t[rep], sz[rep], ds_eff[rep], fade[rep], w_lat[rep]
    alpha = (1 - (1 - w_lat) ** ds_eff) * fade
    col = sxy[:, 0].floor().to(torch.int64)
    row = sxy[:, 1].floor().to(torch.int64)
    inside = (col >= 0) & (col < res) & (row >= 0) & (row < res)
    pix = row * res + col
    pix = torch.where(inside, pix, torch.zeros_like(pix))
    inside &= sz <= depth_flat[pix] + cfg.depth_bias
    inside &= alpha > 1e-4
    keep = torch.nonzero(inside).squeeze(1)
    # global segment id = strand * (P-1) + segment
    gseg = sid[keep] + strand_offset * (p - 1)
    return pix[keep], sz[keep].to(torch.float32), gseg, t[keep], alpha[keep].to(torch.float32)


def _shade(pts, col, normals, point_vis, eye, seg, t, p, light, hair):
    """Shade hair fragments given by global segment ids [K] and in-segment parameter t [K] → linear RGB [K,3]."""
    strand = seg // (p - 1)
    j = seg % (p - 1)
    a, b = pts[strand, j], pts[strand, j + 1]
    tc = t[:, None]
    pos = a * (1 - tc) + b * tc
    tangent = b - a
    tangent = tangent / tangent.norm(dim=1, keepdim=True).clamp(min=1e-9)
    color = col[strand, j] * (1 - tc) + col[strand, j + 1] * tc
    vis = point_vis[strand, j] * (1 - t) + point_vis[strand, j + 1] * t
    view = eye - pos
    view = view / view.norm(dim=1, keepdim=True).clamp(min=1e-9)
    s = (j.to(torch.float32) + t) / (p - 1)
    return shade_hair(color, tangent, normals[strand], view, s, vis, light, hair)
