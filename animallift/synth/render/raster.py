"""Vectorised z-buffer triangle rasteriser (torch, CPU) and texture lookup.

Each triangle's pixel bounding box is expanded into candidate pixels, barycentrics are evaluated for all
candidates at once, and the nearest triangle per pixel wins via `scatter_reduce(amin)` on a packed int64 key
(float32 depth bits << 32 | face id). Positive float32 values compare like their int32 bit patterns, so the
packed key orders by depth first, then by face id (deterministic ties). Candidates are processed in chunks to
bound memory (`max_candidates`).

Inputs are screen-space vertices: x, y in pixels (pixel centre of (row r, col c) at (c + 0.5, r + 0.5)) and
z = camera depth in metres (> 0), or any positive "depth" for orthographic views (shadow maps).
"""
from __future__ import annotations

from dataclasses import dataclass

import torch

_NO_HIT = torch.iinfo(torch.int64).max


@dataclass
class Fragments:
    """Rasteriser output for an H×W image.

    face: int64 [H,W], triangle index or -1 for empty pixels.
    bary: float32 [H,W,3], perspective-correct barycentrics of the visible triangle (0 where empty).
    depth: float32 [H,W], depth of the visible surface (inf where empty).
    """

    face: torch.Tensor
    bary: torch.Tensor
    depth: torch.Tensor

    @property
    def mask(self) -> torch.Tensor:
        """bool [H,W]: pixel covered by a triangle."""
        return self.face >= 0


def rasterize(screen: torch.Tensor, faces: torch.Tensor, height: int, width: int, *,
              perspective: bool = True, near: float = 1e-3, max_candidates: int = 4_000_000) -> Fragments:
    """Rasterise triangles.

    screen: float [N,3] (x px, y px, depth); faces: int64 [F,3]. perspective=True interpolates attributes
    perspective-correctly (1/z weighting, for pinhole views); False for orthographic views.
    Triangles with a vertex nearer than `near` are dropped (no clipping: the camera never enters the animal).
    Both windings are drawn (robust to flipped faces; the nearest surface wins for closed meshes anyway).
    """
    screen = screen.to(torch.float32)
    faces = faces.to(torch.int64)
    tri = screen[faces]  # [F,3,3]
    x, y, z = tri[..., 0], tri[..., 1], tri[..., 2]
    # Pixel-centre bounding boxes: columns c with c + 0.5 in [xmin, xmax].
    c0 = torch.ceil(x.min(1).values - 0.5).clamp(min=0).to(torch.int64)
    c1 = torch.floor(x.max(1).values - 0.5).clamp(max=width - 1).to(torch.int64)
    r0 = torch.ceil(y.min(1).values - 0.5).clamp(min=0).to(torch.int64)
    r1 = torch.floor(y.max(1).values - 0.5).clamp(max=height - 1).to(torch.int64)
    area = (x[:, 1] - x[:, 0]) * (y[:, 2] - y[:, 0]) - (x[:, 2] - x[:, 0]) * (y[:, 1] - y[:, 0])
    ok = (c1 >= c0) & (r1 >= r0) & (z.min(1).values > near) & (area.abs() > 1e-12)
    ok &= torch.isfinite(tri).all(dim=2).all(dim=1)
    fid = torch.nonzero(ok).squeeze(1)
    key = torch.full((height * width,), _NO_HIT, dtype=torch.int64)
    if fid.numel():
        bw = (c1 - c0 + 1)[fid]
        bh = (r1 - r0 + 1)[fid]
        counts = bw * bh
        ends = torch.cumsum(counts, 0)
        # Split the face list into chunks of at most ~max_candidates candidate pixels.
        start = 0
        while start < fid.numel():
            base = ends[start - 1] if start > 0 else torch.tensor(0)
            stop = int(torch.searchsorted(ends, base + max_candidates, right=True))
            stop = max(stop, start + 1)
            sl = slice(start, stop)
            _raster_chunk(key, fid[sl], counts[sl], bw[sl], c0, r0, x, y, z, area, width, perspective)
            start = stop
    hit = key != _NO_HIT
    face = torch.full((height * width,), -1, dtype=torch.int64)
    face[hit] = key[hit] & 0xFFFFFFFF
    bary, depth = _barycentrics(face, x, y, z, area, width, perspective)
    return Fragments(face.view(height, width), bary.view(height, width, 3), depth.view(height, width))


def _edge_weights(px, py, xf, yf, area_f):
    """Screen-space barycentrics [K,3] of points (px, py) [K] in triangles given by xf, yf [K,3]."""
    w0 = (xf[:, 1] - px) * (yf[:, 2] - py) - (xf[:, 2] - px) * (yf[:, 1] - py)
    w1 = (xf[:, 2] - px) * (yf[:, 0] - py) - (xf[:, 0] - px) * (yf[:, 2] - py)
    w2 = (xf[:, 0] - px) * (yf[:, 1] - py) - (xf[:, 1] - px) * (yf[:, 0] - py)
    return torch.stack([w0, w1, w2], dim=1) / area_f[:, None]


def _raster_chunk(key, fid, counts, bw, c0, r0, x, y, z, area, width, perspective):
    total = int(counts.sum())
    owner = torch.repeat_interleave(torch.arange(fid.numel()), counts)
    first = torch.cumsum(counts, 0) - counts
    local = torch.arange(total) - first[owner]
    f = fid[owner]
    col = c0[f] + local % bw[owner]
    row = r0[f] + local // bw[owner]
    px, py = col.to(torch.float32) + 0.5, row.to(torch.float32) + 0.5
    b = _edge_weights(px, py, x[f], y[f], area[f])
    # Top-left-free inclusive test with a tiny epsilon so shared edges leave no cracks.
    inside = (b >= -1e-6).all(dim=1)
    if not inside.any():
        return
    b, f, pix = b[inside], f[inside], (row * width + col)[inside]
    zf = z[f]
    if perspective:
        depth = 1.0 / (b / zf).sum(1)
    else:
        depth = (b * zf).sum(1)
    depth = depth.clamp(min=1e-6).to(torch.float32)
    packed = (depth.view(torch.int32).to(torch.int64) << 32) | f
    key.scatter_reduce_(0, pix, packed, reduce="amin")


def _barycentrics(face, x, y, z, area, width, perspective):
    """Recompute barycentrics and depth for the winning face of every covered pixel."""
    n = face.numel()
    bary = torch.zeros((n, 3), dtype=torch.float32)
    depth = torch.full((n,), float("inf"), dtype=torch.float32)
    hit = torch.nonzero(face >= 0).squeeze(1)
    if hit.numel() == 0:
        return bary, depth
    f = face[hit]
    px = (hit % width).to(torch.float32) + 0.5
    py = (hit // width).to(torch.float32) + 0.5
    b = _edge_weights(px, py, x[f], y[f], area[f]).clamp(min=0)
    b = b / b.sum(1, keepdim=True).clamp(min=1e-12)
    zf = z[f]
    if perspective:
        bp = b / zf
        s = bp.sum(1, keepdim=True)
        bary[hit] = bp / s
        depth[hit] = 1.0 / s.squeeze(1)
    else:
        bary[hit] = b
        depth[hit] = (b * zf).sum(1)
    return bary, depth


def interpolate(frags: Fragments, faces: torch.Tensor, attr: torch.Tensor) -> torch.Tensor:
    """Interpolate a per-vertex attribute attr [N,C] over the image with index buffer faces [F,3] → [H,W,C].

    `faces` may be a different index buffer than the position faces (e.g. uv_faces indexing uv [U,2]); it must
    have the same F. Empty pixels get 0.
    """
    h, w = frags.face.shape
    out = torch.zeros((h * w, attr.shape[1]), dtype=attr.dtype)
    fc = frags.face.reshape(-1)
    hit = torch.nonzero(fc >= 0).squeeze(1)
    if hit.numel():
        corners = attr[faces[fc[hit]]]  # [K,3,C]
        out[hit] = (frags.bary.reshape(-1, 3)[hit, :, None].to(attr.dtype) * corners).sum(1)
    return out.view(h, w, -1)


def sample_texture(texture: torch.Tensor, uv: torch.Tensor) -> torch.Tensor:
    """Bilinear lookup of texture [Ht,Wt,C] at uv [...,2] → [...,C] (edge-clamped).

    UV convention (contracts): texel (r, c) ↔ uv = ((c + 0.5)/Wt, 1 − (r + 0.5)/Ht).
    """
    ht, wt, ch = texture.shape
    shape = uv.shape[:-1]
    uv = uv.reshape(-1, 2).to(torch.float32)
    cx = (uv[:, 0] * wt - 0.5).clamp(0, wt - 1)
    ry = ((1.0 - uv[:, 1]) * ht - 0.5).clamp(0, ht - 1)
    c0 = cx.floor().to(torch.int64).clamp(max=wt - 2) if wt > 1 else torch.zeros_like(cx, dtype=torch.int64)
    r0 = ry.floor().to(torch.int64).clamp(max=ht - 2) if ht > 1 else torch.zeros_like(ry, dtype=torch.int64)
    fx = (cx - c0).clamp(0, 1)[:, None] if wt > 1 else torch.zeros_like(cx)[:, None]
    fy = (ry - r0).clamp(0, 1)[:, None] if ht > 1 else torch.zeros_like(ry)[:, None]
    c1 = (c0 + 1).clamp(max=wt - 1)
    r1 = (r0 + 1).clamp(max=ht - 1)
    t = texture.reshape(-1, ch)
    a, b = t[r0 * wt + c0], t[r0 * wt + c1]
    c, d = t[r1 * wt + c0], t[r1 * wt + c1]
    out = (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy
    return out.view(*shape, ch)


def face_normals(vertices: torch.Tensor, faces: torch.Tensor) -> torch.Tensor:
    """Unnormalised face normals [F,3] (length = 2 × area), counter-clockwise = outward."""
    v = vertices[faces]
    return torch.cross(v[:, 1] - v[:, 0], v[:, 2] - v[:, 0], dim=1)


def vertex_normals(vertices: torch.Tensor, faces: torch.Tensor) -> torch.Tensor:
    """Area-weighted unit vertex normals [N,3]."""
    fn = face_normals(vertices, faces)
    vn = torch.zeros_like(vertices)
    vn.index_add_(0, faces.reshape(-1), fn.repeat_interleave(3, dim=0))
    return vn / vn.norm(dim=1, keepdim=True).clamp(min=1e-12)


def downsample(img: torch.Tensor, factor: int) -> torch.Tensor:
    """Box-filter downsample [H,W,...] by an integer factor."""
    if factor == 1:
        return img
    h, w = img.shape[:2]
    rest = img.shape[2:]
    return img.reshape(h // factor, factor, w // factor, factor, *rest).mean(dim=(1, 3))
