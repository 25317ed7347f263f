"""Dataset builder on the real pieces: canonical template, morphology, renderer (+ coat/groom when present).

Small settings (64² renders, 16² fur) keep each test to a few seconds of CPU.
"""
from __future__ import annotations

import hashlib
import json
from dataclasses import replace
from types import SimpleNamespace

import numpy as np
import pytest

from animallift.synth import datagen_io as io
from animallift.synth.datagen import DatagenConfig, Parts, build_sample, sample_seed
from animallift.synth.datagen_run import run_datagen
from animallift.synth.pose_apply import root_points

CFG = DatagenConfig(seed=3, res=64, texture_res=64, fur_res=16, strand_points=5, max_render_strands=100,
                    child_strands=0)  # guides only: the roots below are checked against the groom


def _standin_texture(template, species, breed, rng, res):
    return (0.3 + 0.4 * rng.random((res, res, 3))).astype(np.float32), {"standin": True}


def _standin_groom(template, vertices, species, breed, rng, fur_res, strand_points, texture=None, tip_light=None):
    face, bary, valid = template.uv_cell_lookup(fur_res)
    n = template.vertex_normals(vertices)
    nr = np.einsum("hwk,hwkc->hwc", bary, n[template.faces[face]])
    nr /= np.linalg.norm(nr, axis=-1, keepdims=True) + 1e-12
    s = np.linspace(0.0, 0.02, strand_points)[1:]
    offsets = s[:, None] * nr[..., None, :] + (s ** 2)[:, None] * np.array([-8.0, 0.0, -6.0])
    return SimpleNamespace(offsets=offsets.astype(np.float32), density=valid * 3.0, mask=valid, root_face=face,
                           root_bary=bary, colors=np.full(face.shape + (3,), 0.6, np.float32))


def _real_parts_with_standins() -> Parts:
    from animallift.canon import morphology
    from animallift.canon.template import load_template
    from animallift.synth.datagen import breeds_by_species
    from animallift.synth.render.camera import sample_photo_camera as sample_camera
    from animallift.synth.render.render import render, sample_lighting
    from animallift.synth.render.scene import Strands

    def _render(v, f, uv, uvf, tex, strands, cam, light, bg, res, seed):
        return render(v, f, uv, uvf, tex, strands, cam, lighting=light, background=bg, res=res, seed=seed)

    return Parts(template=load_template, breeds=lambda: breeds_by_species(morphology.BREEDS),
                 sample_shape=morphology.sample_continuous, coat_texture=_standin_texture, groom=_standin_groom,
                 sample_camera=sample_camera, sample_lighting=sample_lighting, render=_render,
                 strands=lambda points, colors, widths: Strands(points=points, colors=colors, widths=widths))


@pytest.fixture(scope="module")
def parts():
    pytest.importorskip("animallift.canon.morphology")
    pytest.importorskip("animallift.synth.render.render")
    return _real_parts_with_standins()


def test_real_sample_is_consistent(parts):
    import torch

    torch.set_num_threads(1)
    t = parts.template()
    splits = io.split_of(io.breed_splits(parts.breeds()))
    captured = {}

    def spy(points, colors, widths):
        captured["points"] = points
        return parts.strands(points, colors, widths)

    s = build_sample(4, sample_seed(3, 4), CFG, splits, replace(parts, strands=spy))
    meta = s["meta"]
    assert meta["template_digest"] == t.digest and meta["split"] == splits[meta["breed"]]
    assert s["image"].shape == (64, 64, 3) and s["mask"].shape == (64, 64)
    assert 0.01 < (s["mask"] > 127).mean() < 0.9  # the animal is in frame, not filling it
    # opaque pixels show the body; a few are fur alone (dense child strands past the silhouette: mane, tail)
    assert np.isfinite(s["depth"][s["mask"] > 250]).mean() > 0.95
    # the posed strand roots lie on the posed surface: re-pose the mesh from meta and compare
    from animallift.synth.pose_apply import skin

    posed, _ = skin(s["geometry"]["vertices"], t.dense_weights(), s["geometry"]["joints"], np.asarray(meta["pose"]))
    posed = posed + np.asarray(meta["trans"])
    roots = np.asarray(captured["points"])[:, 0]
    face, bary, valid = t.uv_cell_lookup(CFG.fur_res)
    expect = root_points(posed, t.faces, face[valid], bary[valid])
    assert roots.shape[0] == CFG.max_render_strands <= valid.sum()
    d = np.linalg.norm(roots[:, None] - expect[None], axis=-1).min(axis=1)
    assert d.max() < 1e-4  # metres (meta stores the pose rounded to 1e-6 rad)
    assert np.asarray(meta["trans"])[2] != 0.0 or meta["pose_name"] == "rest"


def test_real_build_same_seed_same_bytes(parts, tmp_path):
    a = run_datagen(tmp_path / "a", 2, CFG, workers=0, parts=parts, progress=False)
    run_datagen(tmp_path / "b", 2, CFG, workers=0, parts=parts, progress=False)
    assert a.made == 2

    def digests(root):
        return {str(p.relative_to(root)): hashlib.sha256(p.read_bytes()).hexdigest()
                for p in sorted(root.rglob("*")) if p.is_file()}

    assert digests(tmp_path / "a") == digests(tmp_path / "b")
    rows = [json.loads(x) for x in (tmp_path / "a" / "manifest.jsonl").read_text().splitlines()]
    assert {r["species"] for r in rows} <= {"dog", "cat", "fox", "wolf", "bear", "lion"}


@pytest.mark.slow
def test_default_parts_on_a_process_cluster(tmp_path):
    """The shipped path: real coat + groom, one LocalCluster worker process."""
    pytest.importorskip("animallift.synth.texture")
    pytest.importorskip("animallift.synth.groom")
    rep = run_datagen(tmp_path / "dask", 2, CFG, workers=1, progress=False)
    assert rep.made == 2 and rep.manifest_rows == 2
    sync = run_datagen(tmp_path / "sync", 2, CFG, workers=0, progress=False)
    assert sync.made == 2
    for sid in ("000000", "000001"):
        for name in ("image.png", "texture.png", "fur.npz", "meta.json"):
            assert (tmp_path / "dask" / "samples" / sid / name).read_bytes() == \
                (tmp_path / "sync" / "samples" / sid / name).read_bytes()
