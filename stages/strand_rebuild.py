"""strand_rebuild: mesh + UV fur maps -> explicit guide strands with rigid per-strand skin weights.

Domain code: :func:`animallift.fur.strand_rebuild.rebuild_strands` (vectorised) on the template's
UV-cell → (face, barycentric) lookup; cells outside the template's UV mask are dropped.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.engine.contract import out
from animallift.engine.params import param
from animallift.engine.stage import declare


@dataclass(frozen=True)
class StrandParams:
    root_width: float = param(0.0006, "strand width at the root, metres (USD widths are diameters)", gt=0.0,
                              le=0.05)
    tip_ratio: float = param(0.1, "tip width as a fraction of the root width", ge=0.0, le=1.0)
    skin_influences: int = param(4, "joints per strand in the rigid root skinning (a root blends at most the 12 "
                                    "joints of its face's 3 corners)", ge=1, le=12)


def strand_rebuild(p: StrandParams, *, geometry, fur) -> dict[str, np.ndarray]:
    """-> the fields of :class:`animallift.fur.strand_rebuild.Strands` + skin_indices/skin_weights [M,K]."""
    from animallift.canon.template import load_template
    from animallift.fur.strand_rebuild import StrandRebuildConfig, rebuild_strands, root_skin_weights

    t = load_template()
    hf = fur["density"].shape[0]
    s = rebuild_strands(t.uv_cell_lookup(hf), geometry["vertices"], t.faces, fur["offsets"], fur["density"],
                        t.uv_mask(hf), uv=t.uv, uv_faces=t.uv_faces,
                        config=StrandRebuildConfig(root_width=p.root_width, tip_ratio=p.tip_ratio))
    idx, w = root_skin_weights(s.face, s.bary, t.faces, t.skin_indices, t.skin_weights, k=p.skin_influences,
                               num_joints=len(t.joints))
    return {"points": s.points, "widths": s.widths, "root_uv": s.root_uv, "child_count": s.child_count,
            "face": s.face, "bary": s.bary, "cell": s.cell, "skin_indices": idx, "skin_weights": w}


DECLARATION = declare(stage="strand_rebuild", implementation="uv_strand_rebuild", version="1",
                      inputs=("geometry", "fur"), params=StrandParams, codec="npz",
                      outputs={"points": out("float32", "M", "P", 3), "widths": out("float32", "M", "P"),
                               "root_uv": out("float32", "M", 2), "child_count": out("int32", "M"),
                               "face": out("int64", "M"), "bary": out("float32", "M", 3),
                               "cell": out("int64", "M", 2), "skin_indices": out("int32", "M", "K"),
                               "skin_weights": out("float32", "M", "K")}, fn=strand_rebuild)
