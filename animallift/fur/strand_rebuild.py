"""UV fur maps → explicit guide strands on a (predicted) mesh, fully vectorised.

The fur head predicts, per cell of an Hf×Wf UV grid, S−1 root-relative offsets (canonical frame, metres) and a
density (child strands per guide). Each cell maps to a point on the template surface through a precomputed
UV-cell → (face, barycentric) lookup (``CanonicalTemplate.uv_cell_lookup(Hf)``); since every predicted mesh
shares the template's topology, the same (face, barycentric) puts the root on the predicted surface.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from animallift.fields import array, param

@dataclass(frozen=True)
class StrandRebuildConfig:
    """Parameters of the rebuild and of its rigid root skin: the strand_rebuild stage's params."""
    root_width: float = param(0.0006, "strand width at the root, metres (USD widths are diameters)", gt=0.0,
                              le=0.05)
    tip_ratio: float = param(0.1, "tip width as a fraction of the root width", ge=0.0, le=1.0)
    skin_influences: int = param(4, "joints per strand in the rigid root skinning (a root blends at most the 12 "
                                    "joints of its face's 3 corners)", ge=1, le=12)


@dataclass(frozen=True)
class Strands:
    """Guide strands, all with P = S points, in the order of their UV cells (row-major)."""
    points: np.ndarray = array("float32", "M", "P", 3, doc="canonical frame, metres; points[:, 0] is the root, "
                                                           "on the mesh surface")
    widths: np.ndarray = array("float32", "M", "P", doc="metres, tapering root → tip")
    root_uv: np.ndarray = array("float32", "M", 2, doc="UV of the root (contracts.md UV convention)")
    child_count: np.ndarray = array("int32", "M", doc="child strands each guide stands for (≥ 0)")
    face: np.ndarray = array("int64", "M", doc="mesh face holding the root")
    bary: np.ndarray = array("float32", "M", 3, doc="barycentric coordinates of the root in its face")
    cell: np.ndarray = array("int64", "M", 2, doc="(row, col) of the UV cell each guide came from")

    def __len__(self) -> int:
        return int(self.points.shape[0])


@dataclass(frozen=True)
class SkinnedStrands(Strands):
    """Strands with their rigid per-strand root skin (:func:`root_skin_weights`): the strand_rebuild stage's
    output."""
    skin_indices: np.ndarray = array("int32", "M", "K")
    skin_weights: np.ndarray = array("float32", "M", "K")

    @property
    def strands(self) -> Strands:
        return Strands(**{f.name: getattr(self, f.name) for f in dataclasses.fields(Strands)})

    @property
    def root_skin(self) -> tuple[np.ndarray, np.ndarray]:
        return self.skin_indices, self.skin_weights


def taper_widths(root_width: np.ndarray | float, points_per_strand: int, tip_ratio: float = 0.1) -> np.ndarray:
    """Widths tapering linearly from ``root_width`` (metres; scalar or [M]) at the root to ``tip_ratio`` × root
    at the tip: float32 [M, P] (or [1, P] for a scalar)."""
    root = np.atleast_1d(np.asarray(root_width, dtype=np.float32))
    s = np.linspace(0.0, 1.0, points_per_strand, dtype=np.float32)
    return root[:, None] * (1.0 - (1.0 - np.float32(tip_ratio)) * s)[None, :]


def cell_centre_uv(rows: np.ndarray, cols: np.ndarray, height: int, width: int) -> np.ndarray:
    """UV of texel centres (contracts.md): uv = ((c + 0.5)/W, 1 − (r + 0.5)/H); float32 [M,2]."""
    return np.stack([(cols + 0.5) / width, 1.0 - (rows + 0.5) / height], axis=-1).astype(np.float32)


def rebuild_strands(lookup: tuple[np.ndarray, np.ndarray, np.ndarray], vertices: np.ndarray, faces: np.ndarray,
                    offsets: np.ndarray, density: np.ndarray, mask: np.ndarray | None = None, *,
                    uv: np.ndarray | None = None, uv_faces: np.ndarray | None = None,
                    config: StrandRebuildConfig = StrandRebuildConfig()) -> Strands:
    """Build guide strands.

    lookup: (face int [Hf,Wf], bary float [Hf,Wf,3], valid bool [Hf,Wf]) from ``t.uv_cell_lookup(Hf)``.
    vertices: float [N,3] the predicted mesh (canonical frame, metres), same topology as ``faces`` int [F,3].
    offsets: float [Hf,Wf,S−1,3] root-relative point offsets (canonical, metres).
    density: float [Hf,Wf] child strands per guide → rounded, clipped at 0. mask: bool [Hf,Wf] fur present.
    uv/uv_faces: the template's UVs; when given, root_uv is the barycentric blend of the face's corner UVs
    (exactly consistent with the root position), otherwise the cell centre.
    A cell is dropped when outside ``mask``, not ``valid``, or when its offsets or density are not finite.
    """
    face_map, bary_map, valid = (np.asarray(a) for a in lookup)
    offsets = np.asarray(offsets)
    density = np.asarray(density)
    hf, wf = density.shape
    if face_map.shape != (hf, wf) or bary_map.shape != (hf, wf, 3) or valid.shape != (hf, wf):
        raise ValueError(f"uv_cell_lookup shapes {face_map.shape}/{bary_map.shape}/{valid.shape} do not match "
                         f"the fur grid {hf}x{wf}; build it with uv_cell_lookup({hf})")
    if offsets.ndim != 4 or offsets.shape[:2] != (hf, wf) or offsets.shape[3] != 3:
        raise ValueError(f"fur offsets must be [{hf}, {wf}, S-1, 3], got {offsets.shape}")
    faces = np.asarray(faces, dtype=np.int64)
    keep = valid.astype(bool) & (face_map >= 0) & (face_map < len(faces))
    keep &= np.isfinite(offsets).all(axis=(2, 3)) & np.isfinite(density)
    if mask is not None:
        keep &= np.asarray(mask, dtype=bool)
    rows, cols = np.nonzero(keep)  # row-major: a deterministic strand order
    face = face_map[rows, cols].astype(np.int64)
    bary = bary_map[rows, cols].astype(np.float32)

    corners = np.asarray(vertices, dtype=np.float32)[faces[face]]            # [M,3,3]
    roots = np.einsum("mk,mkd->md", bary, corners)                           # [M,3]
    points = np.concatenate([roots[:, None], roots[:, None] + offsets[rows, cols].astype(np.float32)], axis=1)
    if uv is not None and uv_faces is not None:
        root_uv = np.einsum("mk,mkd->md", bary, np.asarray(uv, np.float32)[np.asarray(uv_faces)[face]])
    else:
        root_uv = cell_centre_uv(rows, cols, hf, wf)
    child_count = np.clip(np.rint(density[rows, cols]), 0, np.iinfo(np.int32).max).astype(np.int32)
    widths = np.broadcast_to(taper_widths(config.root_width, points.shape[1], config.tip_ratio),
                             points.shape[:2]).astype(np.float32)
    return Strands(points=points.astype(np.float32), widths=widths, root_uv=root_uv.astype(np.float32),
                   child_count=child_count, face=face, bary=bary,
                   cell=np.stack([rows, cols], axis=1).astype(np.int64))


def root_skin_weights(face: np.ndarray, bary: np.ndarray, faces: np.ndarray, skin_indices: np.ndarray,
                      skin_weights: np.ndarray, *, k: int = 4, num_joints: int | None = None
                      ) -> tuple[np.ndarray, np.ndarray]:
    """Skin influences of each strand's root: the barycentric blend of its face's 3 corner vertices' weights.

    face int [M], bary float [M,3], faces int [F,3], skin_indices int [N,K0], skin_weights float [N,K0].
    Returns (indices int32 [M,k], weights float32 [M,k]): the k largest blended weights, largest first,
    renormalised to sum 1 (rows with fewer than k non-zero joints are padded with weight 0).
    """
    face = np.asarray(face, dtype=np.int64)
    m = len(face)
    skin_indices = np.asarray(skin_indices, dtype=np.int64)
    n_joints = int(num_joints if num_joints is not None else skin_indices.max(initial=0) + 1)
    corner = np.asarray(faces, dtype=np.int64)[face]                                  # [M,3]
    idx = skin_indices[corner]                                                        # [M,3,K0]
    w = np.asarray(skin_weights, np.float64)[corner] * np.asarray(bary, np.float64)[:, :, None]
    flat = (np.arange(m)[:, None, None] * n_joints + idx).reshape(-1)
    dense = np.bincount(flat, weights=w.reshape(-1), minlength=m * n_joints).reshape(m, n_joints)
    k_eff = min(k, n_joints)
    top = np.argpartition(-dense, k_eff - 1, axis=1)[:, :k_eff]
    top_w = np.take_along_axis(dense, top, axis=1)
    order = np.argsort(-top_w, axis=1, kind="stable")
    top, top_w = np.take_along_axis(top, order, axis=1), np.take_along_axis(top_w, order, axis=1)
    total = top_w.sum(axis=1, keepdims=True)
    top_w = np.where(total > 0, top_w / np.where(total > 0, total, 1.0), np.eye(1, k_eff))
    if k_eff < k:
        top = np.pad(top, ((0, 0), (0, k - k_eff)))
        top_w = np.pad(top_w, ((0, 0), (0, k - k_eff)))
    return top.astype(np.int32), top_w.astype(np.float32)
