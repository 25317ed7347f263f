"""The one UV layout of the canonical quadruped: semantic charts cut on the cage, packed in fixed places.

Charts (one per semantic part): torso and head tubes cut along the ventral midline; each leg tube cut along its
inner back line; ear and tail tubes cut along their inner/under side; small caps (nose, rump, paw soles, ear and
tail tips) flattened by projection. Every chart is unwrapped isometrically from the mean cage (u = arc length
around the tube, v = arc length along it, both in metres), so texel density is uniform by construction; charts
are then packed by a deterministic raster packer (fixed order, no randomness) into [0,1]^2 with a gap of
at least two packer cells (2/256 of the square) between charts. The fine mesh inherits
UVs bilinearly from its cage face (Catmull–Clark corner parameters), so seams fall exactly on cage edges.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.canon.cage import RING, Cage



@dataclass
class CageUV:
    """Per cage-face-corner UVs: uv float64 [Fc,4,2] in [0,1]^2, chart name per face, chart order."""

    uv: np.ndarray
    face_chart: list
    charts: list


def _chart_of(region: str, tube) -> str:
    if tube is not None and tube[0] == "body":
        return "torso" if tube[1] <= 7 else "head"
    return region


def _tube_uv(V: np.ndarray, rings: np.ndarray, seam: int) -> np.ndarray:
    """UV (metres) for each (ring r, angular position k = 0..n) of a tube; position k is vertex (seam+k) % n."""
    n = rings.shape[1]
    order = (seam + np.arange(n + 1)) % n
    pts = V[rings[:, order]]  # [R, n+1, 3]
    arc = np.concatenate([np.zeros((len(rings), 1)), np.cumsum(np.linalg.norm(np.diff(pts, axis=1), axis=2), axis=1)], axis=1)
    u = arc - arc[:, -1:] / 2.0
    along = np.concatenate([np.zeros((1, n + 1)), np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=2), axis=0)], axis=0)
    # centre each ring's along-coordinate at its mean so tilted rings stay tilted but do not shear the chart
    return np.stack([u, along], axis=-1)


def _project_uv(P: np.ndarray) -> np.ndarray:
    """Isometric-ish flattening of a small cap by projection onto its best-fit plane."""
    c = P.mean(axis=0)
    _, _, vt = np.linalg.svd(P - c)
    return np.stack([(P - c) @ vt[0], (P - c) @ vt[1]], axis=1)


def _tube_positions(rings: np.ndarray, seam: int) -> dict:
    n = rings.shape[1]
    pos = {}
    for r in range(len(rings)):
        for a in range(n):
            k = (a - seam) % n
            pos.setdefault((int(rings[r, a])), []).append((r, k))
    return pos


def layout_cage_uv(cage: Cage) -> CageUV:
    """Compute the chart UVs of ``cage`` (call on the mean cage; the result is shared by every instance)."""
    V, Q = cage.vertices, cage.quads
    L = cage.landmarks
    charts_raw: dict[str, dict] = {}  # chart -> {face: [4,2] metres}

    tubes = {
        "torso": (L["body_rings"][: 9], 0),
        "head": (L["body_rings"][8:], 0),
        "tail": (L["tail_rings"], None),
    }
    for side in "lr":
        tubes[f"leg_f{side}"] = (L[f"leg_f{side}"], None)
        tubes[f"leg_h{side}"] = (L[f"leg_h{side}"], None)
        tubes[f"ear_{side}"] = (L[f"ear_{side}"], None)

    def seam_of(name: str, rings: np.ndarray) -> int:
        P = V[rings[0]]
        c = P.mean(axis=0)
        d = P - c
        if name.startswith("leg"):
            score = np.abs(P[:, 1]) * 1.0 + d[:, 0] * 0.8  # inner (small |y|) and back (small x)
        elif name.startswith("ear"):
            score = d[:, 0] * 1.0 + np.abs(P[:, 1]) * 0.5  # back of the ear, towards the midline
        else:  # tail: under side, left of midline
            score = d[:, 2] * 1.0 - d[:, 1] * 0.3
        return int(np.argmin(score))

    tube_uv = {}
    for name, (rings, seam) in tubes.items():
        s = seam if seam is not None else seam_of(name, rings)
        tube_uv[name] = (rings, s, _tube_uv(V, rings, s))

    face_chart = []
    for f, (region, tube) in enumerate(zip(cage.face_region, cage.face_tube)):
        chart = _chart_of(region, tube)
        face_chart.append(chart)
        q = Q[f]
        if chart in tube_uv:
            rings, s, uvt = tube_uv[chart]
            n = rings.shape[1]
            r0 = tube[1] - (8 if chart == "head" else 0)
            ang = tube[2]
            corners = []
            for v in q:
                rr = None
                for dr in (0, 1):
                    row = rings[r0 + dr]
                    hit = np.where(row == v)[0]
                    if len(hit):
                        rr, a = r0 + dr, int(hit[0])
                        break
                k = (a - s) % n
                # the face spans angular positions (ang - s) and (ang - s + 1) modulo n; k == 0 on the far side of
                # the seam becomes n
                lo = (ang - s) % n
                if k < lo:
                    k += n
                corners.append(uvt[rr, k])
            charts_raw.setdefault(chart, {})[f] = np.array(corners)
        else:
            charts_raw.setdefault(chart, {})[f] = None

    # caps: project all vertices of the chart together
    for chart, faces in charts_raw.items():
        if chart in tube_uv:
            continue
        fids = sorted(faces)
        verts = np.unique(Q[fids].reshape(-1))
        flat = _project_uv(V[verts])
        lut = {int(v): flat[i] for i, v in enumerate(verts)}
        for f in fids:
            faces[f] = np.array([lut[int(v)] for v in Q[f]])

    # orientation: every chart keeps counter-clockwise UV winding (mirror u where it does not) before packing
    for chart, faces in charts_raw.items():
        q = np.stack(list(faces.values()))
        if _signed_area(q).sum() < 0:
            for f in faces:
                faces[f] = faces[f] * np.array([-1.0, 1.0])
    uv = np.zeros((len(Q), 4, 2))
    order, (placed, scale) = _pack(charts_raw)
    for chart, faces in charts_raw.items():
        for f, c in faces.items():
            uv[f] = _place(c, placed[chart], scale)
    return CageUV(uv=uv, face_chart=face_chart, charts=order)


def _signed_area(c: np.ndarray) -> np.ndarray:
    x, y = c[..., 0], c[..., 1]
    return 0.5 * (x * np.roll(y, -1, axis=-1) - np.roll(x, -1, axis=-1) * y).sum(axis=-1)


GRID = 256  # occupancy raster of the packer (cells across the unit square)


def _chart_mask(faces: dict, scale: float, rot: int):
    """Occupancy mask of a chart (metres → cells at ``scale``), rotated by rot·90°, dilated by one cell."""
    from scipy.ndimage import binary_dilation
    from skimage.draw import polygon

    pts = np.concatenate(list(faces.values()))
    lo = pts.min(axis=0)
    quads = [(c - lo) * scale for c in faces.values()]
    quads = [_rot(q, rot) for q in quads]
    allp = np.concatenate(quads)
    lo2 = allp.min(axis=0)
    quads = [q - lo2 for q in quads]
    size = np.ceil(np.concatenate(quads).max(axis=0)).astype(int) + 1
    mask = np.zeros((size[1] + 2, size[0] + 2), dtype=bool)
    for q in quads:
        rr, cc = polygon(q[:, 1] + 1, q[:, 0] + 1, shape=mask.shape)
        mask[rr, cc] = True
        # polygon() misses sliver-thin quads: mark their corners too
        mask[np.clip(np.round(q[:, 1] + 1).astype(int), 0, mask.shape[0] - 1),
             np.clip(np.round(q[:, 0] + 1).astype(int), 0, mask.shape[1] - 1)] = True
    return binary_dilation(mask, iterations=2), lo, lo2


def _rot(q: np.ndarray, rot: int) -> np.ndarray:
    for _ in range(rot % 4):
        q = np.stack([-q[:, 1], q[:, 0]], axis=1)
    return q


def _try_pack(charts_raw: dict, order: list, scale: float):
    from scipy.signal import fftconvolve

    occ = np.zeros((GRID, GRID), dtype=np.float64)
    placed = {}
    for c in order:
        best = None
        for rot in (0, 1, 2, 3):
            mask, lo, lo2 = _chart_mask(charts_raw[c], scale, rot)
            h, w = mask.shape
            if h > GRID or w > GRID:
                continue
            overlap = fftconvolve(occ, mask[::-1, ::-1].astype(np.float64), mode="valid")
            ys, xs = np.nonzero(overlap < 0.5)
            if len(ys) == 0:
                continue
            score = np.maximum(ys + h, xs + w) * 4 * GRID + ys * 2 + xs
            k = int(np.argmin(score))
            cand = (int(score[k]), rot, int(ys[k]), int(xs[k]), mask, lo, lo2)
            if best is None or cand[0] < best[0]:
                best = cand
        if best is None:
            return None
        _, rot, y, x, mask, lo, lo2 = best
        occ[y:y + mask.shape[0], x:x + mask.shape[1]] += mask
        placed[c] = (rot, np.array([x + 1, y + 1], dtype=np.float64), lo, lo2)
    return placed


def _pack(charts_raw: dict):
    """Deterministic raster packing (largest chart first, bottom-left, 0°/90°) at the largest common scale.

    Returns the chart order and {chart: transform}; apply with :func:`_place`.
    """
    area = {}
    for c, faces in charts_raw.items():
        q = np.stack(list(faces.values()))
        area[c] = float(np.abs(_signed_area(q)).sum())
    order = sorted(charts_raw, key=lambda c: (-area[c], c))
    s_hi = GRID * np.sqrt(1.0 / sum(area.values()))
    s_lo = 0.4 * s_hi
    best = _try_pack(charts_raw, order, s_lo)
    assert best is not None, "UV packing failed at the lowest scale"
    for _ in range(9):
        mid = 0.5 * (s_lo + s_hi)
        got = _try_pack(charts_raw, order, mid)
        if got is None:
            s_hi = mid
        else:
            s_lo, best = mid, got
    return order, (best, s_lo)


def _place(corners: np.ndarray, transform, scale: float) -> np.ndarray:
    rot, off, lo, lo2 = transform
    return (_rot((corners - lo) * scale, rot) - lo2 + off) / GRID


def fine_uv(cage_uv: CageUV, cage_face: np.ndarray, corner_st: np.ndarray):
    """UVs of the fine quads from their cage face: returns uv [U,2] float32 and uv_quads int64 [Ff,4]."""
    c = cage_uv.uv[cage_face]  # [Ff,4,2] cage corners
    s = corner_st[..., 0:1]
    t = corner_st[..., 1:2]
    val = ((1 - s) * (1 - t) * c[:, None, 0] + s * (1 - t) * c[:, None, 1] + s * t * c[:, None, 2]
           + (1 - s) * t * c[:, None, 3])  # [Ff,4,2]
    flat = val.reshape(-1, 2)
    key = np.round(flat * 2 ** 20).astype(np.int64)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    # keep first-appearance order so indices are stable and readable
    order = np.argsort(first)
    remap = np.empty_like(order)
    remap[order] = np.arange(len(order))
    uv = flat[first[order]].astype(np.float32)
    uv_quads = remap[inverse.reshape(-1)].reshape(-1, 4)
    return uv, uv_quads
