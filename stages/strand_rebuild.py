"""strand_rebuild: mesh + UV fur maps -> explicit guide strands with rigid per-strand skin weights.

Domain code: :func:`animallift.fur.strand_rebuild.rebuild_strands` (vectorised) on the template's
UV-cell → (face, barycentric) lookup; cells outside the template's UV mask are dropped.
"""
from __future__ import annotations

from animallift.engine.stage import declare
from animallift.fur.strand_rebuild import SkinnedStrands, StrandRebuildConfig
from animallift.parts import Geometry, Groom


def strand_rebuild(p: StrandRebuildConfig, *, geometry: Geometry, fur: Groom) -> SkinnedStrands:
    import dataclasses

    from animallift.canon.template import load_template
    from animallift.fur.strand_rebuild import rebuild_strands, root_skin_weights

    t = load_template()
    hf = fur.density.shape[0]
    s = rebuild_strands(t.uv_cell_lookup(hf), geometry.vertices, t.faces, fur.offsets, fur.density,
                        t.uv_mask(hf), uv=t.uv, uv_faces=t.uv_faces, config=p)
    idx, w = root_skin_weights(s.face, s.bary, t.faces, t.skin_indices, t.skin_weights, k=p.skin_influences,
                               num_joints=len(t.joints))
    return SkinnedStrands(**{f.name: getattr(s, f.name) for f in dataclasses.fields(s)}, skin_indices=idx,
                          skin_weights=w)


DECLARATION = declare(stage="strand_rebuild", implementation="uv_strand_rebuild", version="2", fn=strand_rebuild)
