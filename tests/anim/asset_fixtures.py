"""Plain helpers of the anim tests (a module of its own: `from conftest import` clashes across test folders):
asset dirs as `pipeline run` writes them (OUT/<stem>/: animal.usdc, textures/, asset.json), built directly with
the USD writer on the canonical template (a sampled shape, a procedural coat, synthetic fur maps): the same
layer layout the usd_export stage writes, in well under a second."""
import numpy as np

from animallift.atomic import atomic_write_json


def make_asset_dir(path, *, species="dog", seed=0, fur_seed=0, fur_res=32, strand_points=6, clips=()):
    from animallift.canon.morphology import sample
    from animallift.canon.template import load_template
    from animallift.fur.strand_rebuild import rebuild_strands, root_skin_weights
    from animallift.usd.asset import write_asset
    from animallift.usd.toy import toy_fur_maps

    t = load_template()
    s = sample(species, np.random.default_rng(seed), template=t)
    offsets, density, mask = toy_fur_maps(fur_res, strand_points, seed=fur_seed)
    strands = rebuild_strands(t.uv_cell_lookup(fur_res), s.vertices, t.faces, offsets, density, mask & t.uv_mask(fur_res),
                              uv=t.uv, uv_faces=t.uv_faces)
    skin = root_skin_weights(strands.face, strands.bary, t.faces, t.skin_indices, t.skin_weights, num_joints=35)
    rng = np.random.default_rng(seed + 100)
    ys, xs = np.mgrid[0:64, 0:64] / 63.0
    tex = np.stack([0.3 + 0.5 * xs, 0.25 + 0.4 * ys, 0.2 + 0.3 * rng.random((64, 64))], -1).astype(np.float32)
    path.mkdir(parents=True, exist_ok=True)
    info = {"species": species, "species_probabilities": {species: 1.0}}
    write_asset(path / "animal.usdc", vertices=s.vertices, faces=t.faces, uv=t.uv, uv_faces=t.uv_faces,
                joints=s.joints, skin_indices=t.skin_indices, skin_weights=t.skin_weights, texture=tex,
                strands=strands, root_skin=skin, custom_data=info, clips=clips)
    atomic_write_json(path / "asset.json", info)
    return path


def snapshot(path):
    """{relative path: bytes} of every file under an asset dir (to prove an input was not touched)."""
    return {p.relative_to(path).as_posix(): p.read_bytes() for p in sorted(path.rglob("*")) if p.is_file()}
