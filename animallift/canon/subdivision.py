"""Catmull–Clark subdivision of a closed quad mesh as one fixed sparse matrix.

``subdivide(quads, n_vertices, levels)`` returns S (scipy CSR [V_fine, V_cage]) with V_fine = S · V_cage, the fine
quads, and for every fine quad the cage face it lies in plus the bilinear (s, t) parameters of its corners inside
that cage face (cage corner 0 = (0,0), 1 = (1,0), 2 = (1,1), 3 = (0,1)), which is how UVs, part labels and
any other per-face-corner data follow the subdivision.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp


@dataclass
class Subdivision:
    """S [Vf, Vc] sparse; quads int64 [Ff,4]; cage_face int64 [Ff]; corner_st float64 [Ff,4,2]."""

    S: sp.csr_matrix
    quads: np.ndarray
    cage_face: np.ndarray
    corner_st: np.ndarray


def _one_level(quads: np.ndarray, nv: int):
    """One CC step: returns (M [nv', nv] sparse, child quads [4F,4], parent face [4F], child corner slots)."""
    nf = len(quads)
    e_pairs = np.concatenate([quads[:, [k, (k + 1) % 4]] for k in range(4)], axis=0)  # [4F,2], face-major by k
    e_key = np.sort(e_pairs, axis=1)
    uniq, e_index = np.unique(e_key, axis=0, return_inverse=True)
    e_index = e_index.reshape(4, nf).T  # [F,4] edge id of edge (k, k+1)
    ne = len(uniq)
    # edge -> its two faces
    face_of_slot = np.tile(np.arange(nf), 4)
    order = np.argsort(e_index.T.reshape(-1), kind="stable")
    faces_sorted = face_of_slot[order]
    counts = np.bincount(e_index.T.reshape(-1), minlength=ne)
    if not np.all(counts == 2):
        raise ValueError("Catmull–Clark needs a closed 2-manifold quad mesh (every edge in exactly two faces)")
    edge_faces = faces_sorted.reshape(ne, 2)

    rows, cols, vals = [], [], []
    # face points: indices nv .. nv+nf-1
    for k in range(4):
        rows.append(nv + np.arange(nf)); cols.append(quads[:, k]); vals.append(np.full(nf, 0.25))
    F = sp.csr_matrix((np.concatenate(vals), (np.concatenate(rows) - nv, np.concatenate(cols))), shape=(nf, nv))
    # edge points: (a + b + fp1 + fp2) / 4
    A = sp.csr_matrix((np.full(2 * ne, 0.25), (np.repeat(np.arange(ne), 2), uniq.reshape(-1))), shape=(ne, nv))
    Bf = sp.csr_matrix((np.full(2 * ne, 0.25), (np.repeat(np.arange(ne), 2), edge_faces.reshape(-1))), shape=(ne, nf))
    E = A + Bf @ F
    # vertex points: (Favg + 2 Ravg + (n-3) P) / n
    valence = np.bincount(uniq.reshape(-1), minlength=nv).astype(np.float64)
    vf = sp.csr_matrix((np.ones(4 * nf), (quads.reshape(-1), np.repeat(np.arange(nf), 4))), shape=(nv, nf))
    fav = sp.diags(1.0 / valence) @ vf @ F
    ve = sp.csr_matrix((np.ones(2 * ne), (uniq.reshape(-1), np.repeat(np.arange(ne), 2))), shape=(nv, ne))
    mid = sp.csr_matrix((np.full(2 * ne, 0.5), (np.repeat(np.arange(ne), 2), uniq.reshape(-1))), shape=(ne, nv))
    rav = sp.diags(1.0 / valence) @ ve @ mid
    n = valence
    P = (sp.diags(1.0 / n) @ fav) + (sp.diags(2.0 / n) @ rav) + sp.diags((n - 3.0) / n)
    M = sp.vstack([P, F, E]).tocsr()
    # children: for corner k of face f: (v_k, e_k, fp, e_{k-1})
    fp = nv + np.arange(nf)
    ep = nv + nf + e_index
    child = []
    for k in range(4):
        child.append(np.stack([quads[:, k], ep[:, k], fp, ep[:, (k - 1) % 4]], axis=1))
    child = np.stack(child, axis=1).reshape(-1, 4)  # [F*4, 4], face-major
    parent = np.repeat(np.arange(nf), 4)
    slot = np.tile(np.arange(4), nf)
    return M, child, parent, slot, nv + nf + ne


_CORNER_ST = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])


def _child_st(parent_st: np.ndarray, slot: np.ndarray) -> np.ndarray:
    """Corner parameters of the 4 children given the parent's corner parameters [.., 4, 2]."""
    c = parent_st
    centre = c.mean(axis=1)
    out = np.empty_like(c)
    for k in range(4):
        sel = slot == k
        ck = c[sel]
        out[sel, 0] = ck[:, k]
        out[sel, 1] = 0.5 * (ck[:, k] + ck[:, (k + 1) % 4])
        out[sel, 2] = centre[sel]
        out[sel, 3] = 0.5 * (ck[:, k] + ck[:, (k - 1) % 4])
    return out


def subdivide(quads: np.ndarray, n_vertices: int, levels: int = 2) -> Subdivision:
    """``levels`` Catmull–Clark steps of a closed quad cage with ``n_vertices`` vertices."""
    S = sp.identity(n_vertices, format="csr")
    cur = np.asarray(quads, dtype=np.int64)
    nv = n_vertices
    cage_face = np.arange(len(cur))
    st = np.broadcast_to(_CORNER_ST, (len(cur), 4, 2)).copy()
    for _ in range(levels):
        M, child, parent, slot, nv = _one_level(cur, nv)
        S = (M @ S).tocsr()
        st = _child_st(st[parent], slot)
        cage_face = cage_face[parent]
        cur = child
    S.eliminate_zeros()
    return Subdivision(S=S, quads=cur, cage_face=cage_face, corner_st=st)
