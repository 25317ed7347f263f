"""Helpers shared by the tests in tests/usd (a unique module name: several test folders have a conftest)."""
FUR_RES, STRAND_POINTS = 32, 8


def asset_kwargs(animal, strands=None, root_skin=None, **extra):
    kw = dict(vertices=animal.vertices, faces=animal.faces, uv=animal.uv, uv_faces=animal.uv_faces,
              joints=animal.joints, skin_indices=animal.skin_indices, skin_weights=animal.skin_weights,
              texture=animal.texture, strands=strands, root_skin=root_skin)
    kw.update(extra)
    return kw
