"""The canonical quadruped template: one topology, one UV layout, one SMAL-order rig, one shape space.

Built deterministically from the quad cage (:mod:`animallift.canon.cage`) by Catmull–Clark subdivision as one
fixed sparse matrix. Why a cage: connectivity is fixed by construction (every instance, shape key and prediction
shares it), the surface is closed and smooth, shape keys are cage offsets, and UV charts / part labels / joint
regressors are defined once on cage faces and rings and inherited exactly by the fine mesh.

Frame (used everywhere in the project): **+X forward (tail→head), +Y the animal's left, +Z up, metres; the
paw soles of the grounded mean shape sit at z = 0.** This is SMAL's native frame; USD export converts.
"""
from __future__ import annotations

import hashlib
import json
import os
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path

import numpy as np

from animallift.atomic import atomic_output
from animallift.canon.cage import build_cage
from animallift.canon.parts import PART_NAMES, cage_face_parts
from animallift.canon.rig import joint_definitions, regressor_matrix
from animallift.canon.shape_space import SHAPE_KEY_NAMES, cage_key_deltas
from animallift.canon.skeleton import JOINT_NAMES, PARENTS
from animallift.canon.skinning import compute_weights
from animallift.canon.subdivision import subdivide
from animallift.canon.uv_layout import fine_uv, layout_cage_uv
from animallift.canon.uv_raster import rasterize_uv

TEMPLATE_VERSION = 1


@dataclass(frozen=True)
class TemplateConfig:
    """How the template is built."""

    levels: int = 2
    """Catmull–Clark levels applied to the ~390-vertex cage: 1 → ~1.5k, 2 → ~6.2k (default), 3 → ~25k vertices."""
    skin_tau: float = 4.0
    """Heat-diffusion time of the skinning weights, in squared fine-mesh edges (larger = smoother joints)."""


@dataclass(eq=False)
class CanonicalTemplate:
    """The shared-topology canonical quadruped (mean shape, canonical pose: every joint rotation zero).

    Arrays (N vertices, F triangles, U uv vertices, K shape keys; frame: +X fwd, +Y left, +Z up, metres):
      vertices float32 [N,3]; faces int64 [F,3] (outward, counter-clockwise); uv float32 [U,2] in [0,1]²;
      uv_faces int64 [F,3] (separate from ``faces``: UV seams); face_part int16 [F] (ids into PART_NAMES);
      joints float32 [35,3]; parents int64 [35]; joint_regressor float32 [35,N] (rows sum to 1);
      skin_indices int64 [N,4]; skin_weights float32 [N,4] (rows sum to 1);
      shape_dirs float32 [K-1,N,3] for the additive keys SHAPE_KEY_NAMES[:-1] (the last key, ``size``, scales);
      ground_vertices int64 [4]: paw-sole centre vertices used to put the paws on z = 0.
    """

    config: TemplateConfig
    vertices: np.ndarray
    faces: np.ndarray
    uv: np.ndarray
    uv_faces: np.ndarray
    face_part: np.ndarray
    joints: np.ndarray
    parents: np.ndarray
    joint_regressor: np.ndarray
    skin_indices: np.ndarray
    skin_weights: np.ndarray
    shape_dirs: np.ndarray
    ground_vertices: np.ndarray
    face_cage: np.ndarray = field(repr=False)
    face_chart: tuple = field(repr=False)
    _raster_cache: dict = field(default_factory=dict, repr=False)

    shape_key_names: tuple = SHAPE_KEY_NAMES
    joint_names: tuple = JOINT_NAMES
    part_names: tuple = PART_NAMES

    # ------------------------------------------------------------------ identity
    @property
    def num_vertices(self) -> int:
        return int(self.vertices.shape[0])

    @property
    def digest(self) -> str:
        """Topology digest: vertex count, faces, UVs, UV faces, part ids and the joint tree (not positions)."""
        h = hashlib.sha256()
        h.update(json.dumps({"v": TEMPLATE_VERSION, "n": self.num_vertices, "joints": list(self.joint_names),
                             "parents": [int(p) for p in self.parents], "parts": list(self.part_names)}).encode())
        for a in (self.faces.astype(np.int64), self.uv_faces.astype(np.int64), self.face_part.astype(np.int16),
                  np.round(self.uv.astype(np.float64) * 2 ** 12).astype(np.int64)):
            h.update(np.ascontiguousarray(a).tobytes())
        return "cq1-" + h.hexdigest()[:24]

    # ------------------------------------------------------------------ shape
    def shape(self, coeffs) -> tuple[np.ndarray, np.ndarray]:
        """(vertices float32 [N,3], joints float32 [35,3]) for shape coefficients [K] (order: shape_key_names)."""
        c = np.asarray(coeffs, dtype=np.float64).reshape(-1)
        if c.shape[0] != len(self.shape_key_names):
            raise ValueError(f"expected {len(self.shape_key_names)} shape coefficients "
                             f"({', '.join(self.shape_key_names)}), got {c.shape[0]}")
        v = self.vertices.astype(np.float64) + np.tensordot(c[:-1], self.shape_dirs.astype(np.float64), axes=1)
        v = v * (1.0 + c[-1])
        v = self.ground(v)
        return v.astype(np.float32), self.regress_joints(v)

    def ground(self, vertices: np.ndarray) -> np.ndarray:
        """Translate along z so the mean of the four paw-sole centres sits at z = 0 (linear in the vertices)."""
        v = np.array(vertices, dtype=np.float64, copy=True)
        v[..., 2] -= v[..., self.ground_vertices, 2].mean(axis=-1, keepdims=True)
        return v

    def regress_joints(self, vertices) -> np.ndarray:
        """Joint positions [.., 35, 3] of (a batch of) meshes [.., N, 3]: J = R · V."""
        return np.einsum("jn,...nc->...jc", self.joint_regressor, np.asarray(vertices, dtype=np.float64)).astype(np.float32)

    def dense_weights(self) -> np.ndarray:
        """Skin weights as a dense float32 [N, 35] matrix."""
        w = np.zeros((self.num_vertices, len(self.joint_names)), dtype=np.float32)
        np.put_along_axis(w, self.skin_indices, self.skin_weights, axis=1)
        return w

    def vertex_normals(self, vertices=None) -> np.ndarray:
        """Area-weighted unit vertex normals [N,3] of ``vertices`` (default: the mean shape)."""
        v = self.vertices if vertices is None else np.asarray(vertices)
        tri = v[self.faces].astype(np.float64)
        fn = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
        n = np.zeros((len(v), 3))
        for k in range(3):
            np.add.at(n, self.faces[:, k], fn)
        return (n / (np.linalg.norm(n, axis=1, keepdims=True) + 1e-20)).astype(np.float32)

    # ------------------------------------------------------------------ UV-space maps
    def uv_raster(self, res: int) -> tuple[np.ndarray, np.ndarray]:
        """(face int64 [res,res], bary float32 [res,res,3]) of the UV layout, cached per resolution."""
        if res not in self._raster_cache:
            self._raster_cache[res] = rasterize_uv(self.uv, self.uv_faces, int(res))
        return self._raster_cache[res]

    def uv_mask(self, res: int) -> np.ndarray:
        """bool [res,res]: texels covered by a chart."""
        return self.uv_raster(res)[0] >= 0

    def part_label_map(self, res: int) -> np.ndarray:
        """int16 [res,res] part id per texel (ids into PART_NAMES), -1 outside the charts."""
        face, _ = self.uv_raster(res)
        out = np.full(face.shape, -1, dtype=np.int16)
        inside = face >= 0
        out[inside] = self.face_part[face[inside]]
        return out

    def position_map(self, res: int, vertices=None) -> np.ndarray:
        """float32 [res,res,3] 3-D surface point per texel (NaN outside the charts)."""
        v = self.vertices if vertices is None else np.asarray(vertices)
        face, bary = self.uv_raster(res)
        out = np.full(face.shape + (3,), np.nan, dtype=np.float32)
        inside = face >= 0
        corners = v[self.faces[face[inside]]]  # [M,3,3]
        out[inside] = np.einsum("mk,mkc->mc", bary[inside], corners)
        return out

    def uv_cell_lookup(self, res: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """UV-cell → surface lookup for fur grids: (face int64 [res,res], bary float32 [res,res,3], valid bool)."""
        face, bary = self.uv_raster(res)
        return face, bary, face >= 0


def _triangulate(quads: np.ndarray, verts: np.ndarray) -> np.ndarray:
    """Split each quad along its shorter diagonal in the mean shape: [2F,3], quad f → triangles 2f, 2f+1."""
    d02 = np.linalg.norm(verts[quads[:, 0]] - verts[quads[:, 2]], axis=1)
    d13 = np.linalg.norm(verts[quads[:, 1]] - verts[quads[:, 3]], axis=1)
    use02 = d02 <= d13
    t = np.empty((len(quads), 2, 3), dtype=np.int64)
    t[use02, 0] = quads[use02][:, [0, 1, 2]]
    t[use02, 1] = quads[use02][:, [0, 2, 3]]
    t[~use02, 0] = quads[~use02][:, [0, 1, 3]]
    t[~use02, 1] = quads[~use02][:, [1, 2, 3]]
    return t.reshape(-1, 3), use02


def _exact_regress(R: np.ndarray, V: np.ndarray) -> np.ndarray:
    """R [J,N] · V [N,3] as float64 [J,3] with exactly rounded sums (``math.fsum``) over each row's non-zero
    weights. A BLAS matmul picks its kernel by CPU, and an AMD EPYC and the machine that recorded the template's
    bytes disagreed in the last bit of some joints; exact sums are the same bytes on every machine."""
    import math

    R = np.asarray(R, dtype=np.float64)
    out = np.zeros((R.shape[0], V.shape[1]), dtype=np.float64)
    for j in range(R.shape[0]):
        nz = np.flatnonzero(R[j])
        for c in range(V.shape[1]):
            out[j, c] = math.fsum((R[j, nz] * V[nz, c]).tolist())
    return out


def build_template(config: TemplateConfig | None = None) -> CanonicalTemplate:
    """Build the template from scratch (deterministic; ~2 s at the default config)."""
    cfg = config or TemplateConfig()
    cage = build_cage()
    nc = len(cage.vertices)
    sub = subdivide(cage.quads, nc, cfg.levels)
    V = sub.S @ cage.vertices
    faces, use02 = _triangulate(sub.quads, V)
    face_cage = np.repeat(sub.cage_face, 2)
    cage_parts = cage_face_parts(cage.face_region, cage.face_tube)
    face_part = cage_parts[face_cage]

    cuv = layout_cage_uv(cage)
    uv, uv_quads = fine_uv(cuv, sub.cage_face, sub.corner_st)
    uv_faces = np.empty((len(uv_quads), 2, 3), dtype=np.int64)
    uv_faces[use02, 0] = uv_quads[use02][:, [0, 1, 2]]
    uv_faces[use02, 1] = uv_quads[use02][:, [0, 2, 3]]
    uv_faces[~use02, 0] = uv_quads[~use02][:, [0, 1, 3]]
    uv_faces[~use02, 1] = uv_quads[~use02][:, [1, 2, 3]]
    uv_faces = uv_faces.reshape(-1, 3)

    # grounding: the sole cap's face point after level 1 keeps index nc + f in every later level
    sole_faces = [f for f, r in enumerate(cage.face_region) if r.startswith("sole_")]
    ground_vertices = np.array([nc + f for f in sole_faces], dtype=np.int64) if cfg.levels >= 1 else \
        np.array([cage.quads[f, 0] for f in sole_faces])
    V[:, 2] -= V[ground_vertices, 2].mean()

    deltas = cage_key_deltas()
    shape_dirs = np.stack([sub.S @ d for d in deltas]).astype(np.float32)

    defs, end_defs = joint_definitions(cage)
    R = regressor_matrix(defs, len(V))
    joints = _exact_regress(R, V)
    Re = regressor_matrix({**{k: v for k, v in end_defs.items()},
                           **{k: {0: 0.0} for k in defs if k not in end_defs}}, len(V))
    from animallift.canon.skeleton import JOINT_INDEX
    bone_ends = {k: _exact_regress(Re[JOINT_INDEX[k]][None], V)[0] for k in end_defs}

    vertex_region = [None] * len(V)
    vertex_part = np.zeros(len(V), dtype=np.int64)
    for f in range(len(faces) - 1, -1, -1):  # lowest face index wins: a stable choice on region borders
        for v in faces[f]:
            vertex_region[v] = cage.face_region[face_cage[f]]
            vertex_part[v] = face_part[f]
    skin_idx, skin_w = compute_weights(V, faces, vertex_region, vertex_part, joints, bone_ends, cfg.skin_tau)

    return CanonicalTemplate(
        config=cfg, vertices=V.astype(np.float32), faces=faces, uv=uv, uv_faces=uv_faces,
        face_part=face_part.astype(np.int16), joints=joints.astype(np.float32),
        parents=np.asarray(PARENTS, dtype=np.int64), joint_regressor=R, skin_indices=skin_idx,
        skin_weights=skin_w, shape_dirs=shape_dirs, ground_vertices=ground_vertices, face_cage=face_cage,
        face_chart=tuple(cuv.face_chart),
    )


_ARRAYS = ("vertices", "faces", "uv", "uv_faces", "face_part", "joints", "parents", "joint_regressor",
           "skin_indices", "skin_weights", "shape_dirs", "ground_vertices", "face_cage")


def _source_digest(cfg: TemplateConfig) -> str:
    """Hash of the config and of every module the template is built from (the disk cache's key)."""
    h = hashlib.sha256(json.dumps([TEMPLATE_VERSION, cfg.levels, cfg.skin_tau]).encode())
    here = Path(__file__).parent
    for name in sorted(p.name for p in here.glob("*.py")):
        h.update(name.encode())
        h.update((here / name).read_bytes())
    return h.hexdigest()[:20]


def _cache_dir() -> Path:
    root = os.environ.get("ANIMALLIFT_CACHE") or os.path.join(os.path.expanduser("~"), ".cache", "animallift")
    return Path(root) / "template"


@lru_cache(maxsize=4)
def load_template(config: TemplateConfig | None = None) -> CanonicalTemplate:
    """The canonical template for ``config`` (default config if None).

    Built once per process; also cached on disk (``$ANIMALLIFT_CACHE`` or ~/.cache/animallift), keyed by the
    config and the source of this package, so a code change always rebuilds. The file is plain npz (no pickle).
    """
    cfg = config or TemplateConfig()
    path = _cache_dir() / f"template-{_source_digest(cfg)}.npz"
    if path.exists():
        try:
            with np.load(path, allow_pickle=False) as z:
                arrays = {k: z[k] for k in _ARRAYS}
                face_chart = tuple(str(c) for c in z["face_chart"])
            return CanonicalTemplate(config=cfg, face_chart=face_chart, **arrays)
        except (OSError, KeyError, ValueError):
            pass  # unreadable cache entry: rebuild and overwrite below
    t = build_template(cfg)
    try:
        with atomic_output(path) as tmp, open(tmp, "wb") as fh:
            np.savez(fh, face_chart=np.array(t.face_chart), **{k: getattr(t, k) for k in _ARRAYS})
    except OSError:
        pass  # a read-only home is fine: the template was built in memory
    return t
