"""Seeded 3-D procedural noise for surface points (value noise, fBm, domain warp, cellular spots), numpy.

Coat patterns are evaluated on the canonical surface, so every function takes points ``p`` float [..., 3]
(metres, canonical frame) and a ``frequency`` in cycles per metre. Everything is a pure function of
(points, seed): the same seed gives the same bytes. Outputs are float32.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree

_BITS = 6  # lattice table 64³ (1 MiB): the period (64 cells) exceeds an animal at every frequency we use
_N = 1 << _BITS
_MASK = _N - 1


def _rotations(rng: np.random.Generator, k: int) -> np.ndarray:
    """k random rotation matrices float32 [k,3,3] (one per octave: hides lattice axes, decorrelates octaves)."""
    q, _ = np.linalg.qr(rng.normal(size=(k, 3, 3)))
    return q.astype(np.float32)


class Noise3:
    """A seeded value-noise lattice in 3-D. ``seed`` int; all tables come from ``default_rng(seed)``."""

    def __init__(self, seed: int):
        rng = np.random.default_rng(int(seed) & 0xFFFFFFFF)
        self.table = rng.uniform(-1.0, 1.0, _N ** 3).astype(np.float32)
        self.offset = rng.uniform(0.0, 50.0, (8, 3)).astype(np.float32)
        self.rot = _rotations(rng, 8)

    def value(self, p: np.ndarray, frequency: float, octave: int = 0) -> np.ndarray:
        """Smooth value noise, float32 [...] with values in [-1, 1] (std ≈ 0.4), quintic interpolation."""
        p = np.asarray(p, dtype=np.float32)
        q = (p @ self.rot[octave % 8].T) * np.float32(frequency) + self.offset[octave % 8]
        f = np.floor(q)
        i = f.astype(np.int32)
        t = q - f
        w = t * t * t * (t * (t * 6.0 - 15.0) + 10.0)
        ix, iy, iz = (i[..., 0] & _MASK) << (2 * _BITS), (i[..., 1] & _MASK) << _BITS, i[..., 2] & _MASK
        jx, jy, jz = ((i[..., 0] + 1) & _MASK) << (2 * _BITS), ((i[..., 1] + 1) & _MASK) << _BITS, (i[..., 2] + 1) & _MASK
        wx, wy, wz = w[..., 0], w[..., 1], w[..., 2]
        tb = self.table
        out = None
        for ax, wxs in ((ix, 1.0 - wx), (jx, wx)):
            for ay, wys in ((iy, 1.0 - wy), (jy, wy)):
                axy = ax | ay
                term = wxs * wys * (tb[axy | iz] * (1.0 - wz) + tb[axy | jz] * wz)
                out = term if out is None else out + term
        return out.astype(np.float32)

    def fbm(self, p: np.ndarray, frequency: float, octaves: int = 4, gain: float = 0.5,
            lacunarity: float = 2.03) -> np.ndarray:
        """Fractal sum of value noise, divided by the amplitude sum (values ≈ [-1, 1], std ≈ 0.3), float32."""
        total = np.zeros(np.shape(p)[:-1], dtype=np.float32)
        amp, norm, freq = 1.0, 0.0, float(frequency)
        for k in range(int(octaves)):
            total += np.float32(amp) * self.value(p, freq, k)
            norm += amp
            amp *= gain
            freq *= lacunarity
        return total / np.float32(norm)

    def warp(self, p: np.ndarray, frequency: float, amount: float, octaves: int = 3) -> np.ndarray:
        """Domain-warped points p + amount · (fbm, fbm, fbm) (``amount`` in metres), float32 [..., 3]."""
        p = np.asarray(p, dtype=np.float32)
        d = np.stack([self.fbm(p + np.float32(11.7 * (k + 1)), frequency, octaves) for k in range(3)], axis=-1)
        return p + np.float32(amount) * d


class Cells:
    """Cellular (Worley) field over explicit feature points on the surface: F1, F2 and the F1 cell's id.

    ``features`` float [K,3] metres (e.g. area-uniform surface samples). F1/F2 are distances in metres.
    """

    def __init__(self, features: np.ndarray):
        self.features = np.asarray(features, dtype=np.float64)
        self.tree = cKDTree(self.features)

    def query(self, p: np.ndarray):
        """(F1 float32 [...], F2 float32 [...], id int64 [...]) for points [..., 3]."""
        p = np.asarray(p, dtype=np.float64)
        d, i = self.tree.query(p.reshape(-1, 3), k=2)
        sh = p.shape[:-1]
        return d[:, 0].astype(np.float32).reshape(sh), d[:, 1].astype(np.float32).reshape(sh), i[:, 0].reshape(sh)


def surface_samples(vertices: np.ndarray, faces: np.ndarray, count: int, rng: np.random.Generator,
                    face_weight: np.ndarray | None = None) -> np.ndarray:
    """``count`` points float64 [count,3] on the mesh, density ∝ area × face_weight (sqrt barycentric trick)."""
    tri = np.asarray(vertices, dtype=np.float64)[faces]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    w = area if face_weight is None else area * np.asarray(face_weight, dtype=np.float64)
    f = rng.choice(len(faces), size=int(count), p=w / w.sum())
    r1, r2 = rng.random(int(count)), rng.random(int(count))
    s = np.sqrt(r1)
    b = np.stack([1 - s, s * (1 - r2), s * r2], axis=1)
    return np.einsum("mk,mkc->mc", b, tri[f])


def smoothstep(e0: float, e1: float, x) -> np.ndarray:
    """Hermite step from 0 at e0 to 1 at e1 (e0 > e1 gives the falling step), float32."""
    t = np.clip((np.asarray(x, dtype=np.float32) - np.float32(e0)) / np.float32(e1 - e0), 0.0, 1.0)
    return (t * t * (3.0 - 2.0 * t)).astype(np.float32)
