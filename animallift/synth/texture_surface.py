"""Per-texel surface context for coat painting: positions, normals, parts, comb field, soft region masks.

Smooth pattern fields are evaluated on a per-face barycentric lattice (K subdivisions per edge; points on a
shared edge are the same 3-D points for both faces) and interpolated linearly to the texels. The result is a
continuous function on the surface, so texels on either side of a UV seam that map to the same 3-D point get
the same value, at ~4× fewer noise evaluations than evaluating every texel.
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np

from animallift.canon.parts import PART_ID
from animallift.canon.skeleton import JOINT_NAMES
from animallift.synth import groom_fields as gf

LATTICE_K = 3


@lru_cache(maxsize=8)
def _lattice_weights(k: int) -> tuple[np.ndarray, np.ndarray]:
    """(barycentric weights float32 [Q,3] of the lattice points, index table int64 [k+1,k+1] (i,j) → q)."""
    w, idx = [], np.full((k + 1, k + 1), -1, dtype=np.int64)
    for i in range(k + 1):
        for j in range(k + 1 - i):
            idx[i, j] = len(w)
            w.append(((k - i - j) / k, i / k, j / k))
    return np.asarray(w, dtype=np.float32), idx


def _lattice_interp(face: np.ndarray, bary: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """For texels (face [M], bary [M,3]): flat lattice indices int64 [M,3] and weights float32 [M,3]."""
    _, idx = _lattice_weights(k)
    q = idx.max() + 1
    x, y = bary[:, 1] * k, bary[:, 2] * k
    i0 = np.clip(np.floor(x), 0, k - 1).astype(np.int64)
    j0 = np.clip(np.floor(y), 0, k - 1).astype(np.int64)
    fx, fy = x - i0, y - j0
    upper = (fx + fy > 1.0) & (i0 + j0 + 2 <= k)
    ci = np.where(upper[:, None], np.stack([i0 + 1, i0, i0 + 1], 1), np.stack([i0, i0 + 1, i0], 1))
    cj = np.where(upper[:, None], np.stack([j0 + 1, j0 + 1, j0], 1), np.stack([j0, j0, j0 + 1], 1))
    w = np.where(upper[:, None], np.stack([fx + fy - 1, 1 - fx, 1 - fy], 1), np.stack([1 - fx - fy, fx, fy], 1))
    ci, cj = np.clip(ci, 0, k), np.clip(cj, 0, k)
    flat = idx[ci, np.minimum(cj, k - ci)]
    return face[:, None] * q + flat, w.astype(np.float32)


class Surface:
    """Everything a coat layer needs about the texels inside the UV charts (M texels, row-major order).

    p float32 [M,3] positions (canonical, metres) of ``vertices`` (default: mean shape); n [M,3] unit normals;
    part int16 [M]; comb [M,3] unit fur direction; joints {name: [3]}; lm landmarks (eyes, nose, chin);
    inside bool [res,res] (the UV mask).
    """

    def __init__(self, template, res: int, vertices=None, k: int = LATTICE_K):
        self.t = template
        self.res = int(res)
        self.v = np.asarray(template.vertices if vertices is None else vertices, dtype=np.float32)
        face, bary = template.uv_raster(self.res)
        self.inside = face >= 0
        self.face = face[self.inside]
        self.bary = bary[self.inside].astype(np.float32)
        self.part = template.face_part[self.face]
        corners = self.v[template.faces[self.face]]
        self.p = np.einsum("mk,mkc->mc", self.bary, corners).astype(np.float32)
        vn = template.vertex_normals(self.v)
        self.n = self._unit(self.from_vertices(vn))
        self.comb = self._unit(self.from_vertices(gf.comb_field(template, self.v, normals=vn)))
        self.joints = dict(zip(JOINT_NAMES, template.regress_joints(self.v)))
        self.lm = gf.landmarks(template, self.v)
        self.k = k
        w, _ = _lattice_weights(k)
        tri = self.v[template.faces]  # [F,3,3]
        pts = np.einsum("qk,fkc->fqc", w, tri).reshape(-1, 3)
        # lattice points on shared edges/corners repeat across faces: evaluate each distinct 3-D point once
        key = np.round(pts.astype(np.float64) * 1e6).astype(np.int64)
        _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
        self.lattice_points = pts[first]
        li, self._lw = _lattice_interp(self.face, self.bary, k)
        self._li = inverse.reshape(-1)[li]
        self._soft: dict = {}

    @staticmethod
    def _unit(x: np.ndarray) -> np.ndarray:
        return (x / (np.linalg.norm(x, axis=-1, keepdims=True) + 1e-12)).astype(np.float32)

    @property
    def m(self) -> int:
        return int(self.p.shape[0])

    def from_vertices(self, values: np.ndarray) -> np.ndarray:
        """Per-vertex values [N, ...] → per-texel [M, ...] by barycentric interpolation."""
        v = np.asarray(values, dtype=np.float32)[self.t.faces[self.face]]  # [M,3,...]
        b = self.bary.reshape((-1, 3) + (1,) * (v.ndim - 2))
        return (b * v).sum(axis=1).astype(np.float32)

    def field(self, fn) -> np.ndarray:
        """Evaluate ``fn(points [P,3]) -> [P] or [P,C]`` on the face lattice and interpolate to the texels."""
        vals = np.asarray(fn(self.lattice_points), dtype=np.float32)
        g = vals[self._li]  # [M,3,...]
        w = self._lw.reshape((-1, 3) + (1,) * (g.ndim - 2))
        return (w * g).sum(axis=1).astype(np.float32)

    def soft(self, *names: str, iterations: int = 3) -> np.ndarray:
        """float32 [M] in [0,1]: soft indicator of the named parts (smoothed on the mesh, no seams)."""
        key = (names, iterations)
        if key not in self._soft:
            self._soft[key] = self.from_vertices(gf.part_indicator(self.t, names, iterations))
        return self._soft[key]

    def is_part(self, *names: str) -> np.ndarray:
        """bool [M]: texels whose face belongs to one of the named parts."""
        return np.isin(self.part, [PART_ID[n] for n in names])

    def dist(self, point: np.ndarray) -> np.ndarray:
        """float32 [M]: Euclidean distance (metres) from each texel's surface point to ``point`` [3]."""
        return np.linalg.norm(self.p - np.asarray(point, dtype=np.float32), axis=1)

    def height(self) -> np.ndarray:
        """float32 [M]: texel height above the ground divided by the elbow height (≈ 1 at the elbow)."""
        elbow = 0.5 * (self.joints["LLeg2"][2] + self.joints["LLegBack2"][2])
        return self.p[:, 2] / max(float(elbow), 1e-3)
