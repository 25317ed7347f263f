"""Area-weighted vertex normals of a triangle mesh (numpy): USD export, its edits and clip checks, and the
training frames read this one. The differentiable renderer keeps its torch twin
(:func:`animallift.synth.render.raster.vertex_normals`), which runs on tensors inside the render graph, and
``CanonicalTemplate.vertex_normals`` its own (canon/template.py: the committed breed and coat tables carry a
digest of the canon sources' bytes, so an edit there would make them stale)."""
from __future__ import annotations

import numpy as np


def vertex_normals(vertices: np.ndarray, faces: np.ndarray) -> np.ndarray:
    """Unit vertex normals float64 [N,3] for counter-clockwise (outward) triangles ``faces`` int [F,3]: each
    vertex sums its faces' cross products (length 2 × area, so larger faces weigh more); a vertex of no face
    (or of degenerate faces only) gets a zero normal."""
    v = np.asarray(vertices, dtype=np.float64)
    f = np.asarray(faces, dtype=np.int64)
    fn = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])  # length = 2 × area
    n = np.zeros_like(v)
    for corner in range(3):
        np.add.at(n, f[:, corner], fn)
    length = np.linalg.norm(n, axis=1, keepdims=True)
    return n / np.where(length > 0, length, 1.0)
