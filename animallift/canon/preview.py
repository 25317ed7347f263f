"""Quick shaded previews of canonical meshes (painter's algorithm through matplotlib; no GL).

Used by ``pipeline template`` for side/front sheets; the photo-like renderer lives in animallift.synth.render.
"""
from __future__ import annotations

import numpy as np

VIEWS = {"side": (0.0, 90.0), "front": (0.0, 0.0), "three_quarter": (15.0, 45.0), "top": (89.0, 90.0)}


def _view_matrix(elev_deg: float, azim_deg: float) -> np.ndarray:
    """Rows: screen-right, screen-up, towards-viewer, for a camera at (elev, azim) looking at the origin.

    azim 0 looks at the animal's face (camera on +X), 90 shows its left side (camera on +Y).
    """
    e, a = np.deg2rad(elev_deg), np.deg2rad(azim_deg)
    fwd = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), np.sin(e)])  # towards the viewer
    up0 = np.array([0.0, 0.0, 1.0]) if abs(np.sin(e)) < 0.99 else np.array([-np.cos(a), -np.sin(a), 0.0])
    right = np.cross(up0, fwd)
    right /= np.linalg.norm(right)
    up = np.cross(fwd, right)
    return np.stack([right, up, fwd])


def draw_mesh(ax, vertices: np.ndarray, faces: np.ndarray, face_colors=None, view: str | tuple = "side",
              offset=(0.0, 0.0), light=(0.4, 0.3, 0.85)):
    """Draw a shaded mesh into a matplotlib axis; returns the 2-D bounds used."""
    from matplotlib.collections import PolyCollection

    R = _view_matrix(*VIEWS[view]) if isinstance(view, str) else _view_matrix(*view)
    p = vertices @ R.T
    tri = p[faces]
    n = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    n /= np.linalg.norm(n, axis=1, keepdims=True) + 1e-12
    visible = n[:, 2] > 0
    l = np.asarray(light, dtype=float)
    l /= np.linalg.norm(l)
    shade = 0.35 + 0.65 * np.clip(n @ l, 0, 1)
    base = np.full((len(faces), 3), 0.78) if face_colors is None else np.asarray(face_colors, dtype=float)[:, :3]
    col = np.clip(base * shade[:, None], 0, 1)
    order = np.argsort(tri[:, :, 2].mean(axis=1))
    order = order[visible[order]]
    polys = tri[order][:, :, :2] + np.asarray(offset)
    ax.add_collection(PolyCollection(polys, facecolors=col[order], edgecolors="none", antialiased=False))
    return polys.reshape(-1, 2).min(axis=0), polys.reshape(-1, 2).max(axis=0)


def sheet(meshes: list, titles: list[str], views=("side", "front"), path=None, face_colors=None, dpi=110,
          ground=True, common_scale=True):
    """A grid: one column per mesh, one row per view. ``meshes`` = list of (vertices, faces)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ncol, nrow = len(meshes), len(views)
    fig, axes = plt.subplots(nrow, ncol, figsize=(3.2 * ncol, 2.8 * nrow), squeeze=False)
    span_all = max(float(np.ptp(v, axis=0).max()) for v, _ in meshes) * 0.62
    for c, (v, f) in enumerate(meshes):
        span = span_all if common_scale else float(np.ptp(v, axis=0).max()) * 0.62
        centre = 0.5 * (v.min(axis=0) + v.max(axis=0))
        for r, view in enumerate(views):
            ax = axes[r, c]
            fc = None if face_colors is None else face_colors[c]
            R = _view_matrix(*VIEWS[view])
            cz = (centre @ R.T)[:2]
            draw_mesh(ax, v, f, fc, view, offset=-cz)
            if ground and view in ("side", "front"):
                gz = ((np.array([centre[0], centre[1], 0.0]) @ R.T)[1]) - cz[1]
                ax.axhline(gz, color="0.55", lw=0.8)
            ax.set_xlim(-span, span)
            ax.set_ylim(-span * 0.8, span * 0.8)
            ax.set_aspect("equal")
            ax.axis("off")
            if r == 0:
                ax.set_title(titles[c], fontsize=10)
    fig.tight_layout()
    if path is not None:
        from animallift.canon._io import atomic_savefig
        atomic_savefig(fig, path, dpi=dpi)
    plt.close(fig)
    return fig
