import numpy as np
import pytest

from animallift.fur.strand_rebuild import (StrandRebuildConfig, cell_centre_uv, rebuild_strands,
                                           root_skin_weights, taper_widths)
from animallift.fur.uv_lookup import uv_cell_lookup
from animallift.usd.toy import toy_animal, toy_fur_maps

RES, S = 32, 6


@pytest.fixture(scope="module")
def animal():
    return toy_animal(subdivisions=3)


@pytest.fixture(scope="module")
def lookup(animal):
    return animal.uv_cell_lookup(RES)


@pytest.fixture(scope="module")
def maps():
    return toy_fur_maps(RES, S, seed=1)


def _point_to_triangle_distance(p, a, b, c):
    """Distance from points p [M,3] to the planes of triangles (a, b, c) [M,3] (bary >= 0 is checked elsewhere)."""
    n = np.cross(b - a, c - a)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    return np.abs(np.einsum("md,md->m", p - a, n))


def test_shapes_and_dtypes(animal, lookup, maps):
    offsets, density, mask = maps
    s = rebuild_strands(lookup, animal.vertices, animal.faces, offsets, density, mask)
    m = int((lookup[2] & mask).sum())
    assert m > 100 and len(s) == m
    assert s.points.shape == (m, S, 3) and s.points.dtype == np.float32
    assert s.widths.shape == (m, S) and s.root_uv.shape == (m, 2) and s.child_count.shape == (m,)
    assert s.child_count.dtype == np.int32 and s.face.shape == (m,) and s.bary.shape == (m, 3)
    assert np.allclose(s.bary.sum(1), 1, atol=1e-5) and (s.bary >= 0).all()


def test_roots_lie_on_the_predicted_surface_and_offsets_are_root_relative(animal, lookup, maps):
    offsets, density, mask = maps
    # a "predicted" mesh: the template deformed (same topology) — roots must follow it
    predicted = animal.vertices * np.array([1.2, 0.9, 1.1], np.float32) + np.array([0.05, 0, 0.02], np.float32)
    s = rebuild_strands(lookup, predicted, animal.faces, offsets, density, mask)
    tri = predicted[animal.faces[s.face]]
    assert _point_to_triangle_distance(s.points[:, 0], tri[:, 0], tri[:, 1], tri[:, 2]).max() < 1e-6
    rows, cols = s.cell.T
    assert np.allclose(s.points[:, 1:] - s.points[:, :1], offsets[rows, cols], atol=1e-6)


def test_masked_invalid_and_nonfinite_cells_are_dropped(animal, lookup, maps):
    offsets, density, mask = maps
    offsets = offsets.copy()
    face, bary, valid = lookup
    inside = np.argwhere(valid & mask)
    bad = tuple(inside[0])
    offsets[bad] = np.nan
    density = density.copy()
    density[tuple(inside[1])] = np.inf
    s = rebuild_strands(lookup, animal.vertices, animal.faces, offsets, density, mask)
    kept = {tuple(c) for c in s.cell}
    assert bad not in kept and tuple(inside[1]) not in kept
    assert all(mask[r, c] and valid[r, c] for r, c in kept)
    assert len(kept) == int((valid & mask).sum()) - 2
    none = rebuild_strands(lookup, animal.vertices, animal.faces, offsets, density, np.zeros_like(mask))
    assert len(none) == 0 and none.points.shape == (0, S, 3)


def test_child_count_is_rounded_nonnegative_density(animal, lookup, maps):
    offsets, _, mask = maps
    density = np.linspace(-2.0, 7.6, RES * RES, dtype=np.float32).reshape(RES, RES)
    s = rebuild_strands(lookup, animal.vertices, animal.faces, offsets, density, mask)
    rows, cols = s.cell.T
    assert np.array_equal(s.child_count, np.maximum(np.rint(density[rows, cols]), 0).astype(np.int32))


def test_root_uv_matches_the_cell_it_came_from(animal, lookup, maps):
    offsets, density, mask = maps
    s = rebuild_strands(lookup, animal.vertices, animal.faces, offsets, density, mask,
                        uv=animal.uv, uv_faces=animal.uv_faces)
    rows, cols = s.cell.T
    # barycentric UV of the root = the texel centre the lookup was built for
    assert np.abs(s.root_uv - cell_centre_uv(rows, cols, RES, RES)).max() < 1e-5
    plain = rebuild_strands(lookup, animal.vertices, animal.faces, offsets, density, mask)
    assert np.array_equal(plain.root_uv, cell_centre_uv(rows, cols, RES, RES))


def test_widths_taper_from_the_configured_root_width(animal, lookup, maps):
    cfg = StrandRebuildConfig(root_width=0.002, tip_ratio=0.25)
    s = rebuild_strands(lookup, animal.vertices, animal.faces, *maps, config=cfg)
    assert np.allclose(s.widths[:, 0], 0.002) and np.allclose(s.widths[:, -1], 0.0005)
    assert np.allclose(taper_widths(np.array([1.0, 2.0]), 3, 0.5), [[1, 0.75, 0.5], [2, 1.5, 1.0]])


def test_shape_mismatch_is_reported(animal, lookup, maps):
    offsets, density, mask = maps
    with pytest.raises(ValueError, match="uv_cell_lookup"):
        rebuild_strands(lookup, animal.vertices, animal.faces, offsets[:16, :16], density[:16, :16], mask[:16, :16])


def test_root_skin_weights_blend_corners_top4(animal, lookup, maps):
    s = rebuild_strands(lookup, animal.vertices, animal.faces, *maps)
    idx, w = root_skin_weights(s.face, s.bary, animal.faces, animal.skin_indices, animal.skin_weights, num_joints=35)
    assert idx.shape == (len(s), 4) and w.shape == (len(s), 4)
    assert np.allclose(w.sum(1), 1, atol=1e-5) and (np.diff(w, axis=1) <= 1e-7).all()
    # brute-force reference for a few strands
    for m in range(0, len(s), max(len(s) // 7, 1)):
        dense = np.zeros(35)
        for k in range(3):
            v = animal.faces[s.face[m], k]
            np.add.at(dense, animal.skin_indices[v], animal.skin_weights[v] * s.bary[m, k])
        top = np.argsort(-dense, kind="stable")[:4]
        assert np.allclose(w[m], dense[top] / dense[top].sum(), atol=1e-5)
        assert set(idx[m][w[m] > 1e-6]) == set(top[dense[top] > 1e-6])
    # at a vertex (bary = one-hot) the root copies that vertex's weights exactly
    f0 = np.array([0]); one_hot = np.array([[1.0, 0.0, 0.0]], np.float32)
    i0, w0 = root_skin_weights(f0, one_hot, animal.faces, animal.skin_indices, animal.skin_weights, num_joints=35)
    v = animal.faces[0, 0]
    assert dict(zip(i0[0], w0[0])) == pytest.approx(dict(zip(animal.skin_indices[v], animal.skin_weights[v])))


def test_reference_lookup_on_one_triangle():
    uv = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    face, bary, valid = uv_cell_lookup(uv, np.array([[0, 1, 2]]), 8)
    assert valid.sum() == 36                 # centres with u + v <= 1, i.e. col <= row
    assert all(valid[r, c] == (c <= r) for r in range(8) for c in range(8))
    assert valid[7, 0] and not valid[0, 7]             # row 7 = bottom (v small), col 0 = left
    r, c = 7, 0
    u, v = (c + 0.5) / 8, 1 - (r + 0.5) / 8
    assert np.allclose(bary[r, c], [1 - u - v, u, v], atol=1e-6)


def test_vectorised_speed(animal):
    """250k-ish cells must rebuild in well under a second (no Python loop over strands)."""
    import time
    res = 512
    face = np.random.default_rng(0).integers(0, len(animal.faces), (res, res))
    bary = np.full((res, res, 3), 1 / 3, np.float32)
    valid = np.ones((res, res), bool)
    offsets = np.zeros((res, res, 3, 3), np.float32)
    t = time.perf_counter()
    s = rebuild_strands((face, bary, valid), animal.vertices, animal.faces, offsets, np.ones((res, res)), valid)
    root_skin_weights(s.face, s.bary, animal.faces, animal.skin_indices, animal.skin_weights, num_joints=35)
    assert len(s) == res * res and time.perf_counter() - t < 5.0


def test_strands_roundtrip_through_npz(tmp_path, animal, lookup, maps):
    import dataclasses

    from animallift.engine.codecs import CODECS
    from animallift.engine.contract import check_outputs
    from animallift.fur.strand_rebuild import Strands
    s = rebuild_strands(lookup, animal.vertices, animal.faces, *maps)
    check_outputs("strands", Strands, s)  # the fields keep their declared dtypes and shapes
    back = CODECS["arrays"].load(tmp_path, CODECS["arrays"].save(s, tmp_path), Strands)
    for f in dataclasses.fields(Strands):
        value = getattr(s, f.name)
        assert np.array_equal(getattr(back, f.name), value) and getattr(back, f.name).dtype == value.dtype
