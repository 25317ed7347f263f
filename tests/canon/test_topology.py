import numpy as np
import trimesh

from animallift.canon.quality import min_angles_deg, uv_overlap_texels, uv_stats


def test_mesh_is_closed_manifold_and_oriented(template):
    m = trimesh.Trimesh(template.vertices, template.faces, process=False)
    assert m.is_watertight
    assert m.is_winding_consistent
    assert m.euler_number == 2
    assert m.volume > 0  # outward winding
    edges = np.sort(template.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1)
    _, counts = np.unique(edges, axis=0, return_counts=True)
    assert np.all(counts == 2)  # every edge shared by exactly two triangles


def test_size_scale_and_triangle_quality(template):
    assert 4000 <= template.num_vertices <= 12000
    lo, hi = template.vertices.min(axis=0), template.vertices.max(axis=0)
    withers = template.joints[6, 2] + 0.1  # spine3 joint + back thickness
    assert 0.5 < withers < 0.7, withers  # a medium dog, in metres
    assert abs(lo[2]) < 0.02  # paws on the ground plane
    assert abs(lo[1] + hi[1]) < 1e-5  # left/right symmetric
    assert (min_angles_deg(template.vertices, template.faces) >= 20).mean() >= 0.95


def test_uv_layout_valid(template):
    s = uv_stats(template)
    assert s["in_bounds"]
    assert s["flipped_triangles"] == 0
    assert s["coverage"] >= 0.55
    assert s["texel_density_ratio_p95_p5"] <= 2.0
    assert uv_overlap_texels(template.uv, template.uv_faces, res=512) == 0
    assert template.uv_faces.shape == template.faces.shape


def test_uv_charts_cut_where_expected(template):
    """Seams: the belly midline is a seam of the torso chart (vertices on it carry two UVs)."""
    from animallift.canon.parts import PART_ID
    belly = np.isin(template.face_part, [PART_ID["belly"], PART_ID["chest"]])
    f, uvf = template.faces[belly].reshape(-1), template.uv_faces[belly].reshape(-1)
    pairs = np.unique(np.stack([f, uvf], axis=1), axis=0)
    per_vertex = np.bincount(pairs[:, 0])
    on_midline = np.abs(template.vertices[:, 1]) < 1e-6
    multi = np.flatnonzero(per_vertex > 1)
    assert len(multi) > 10 and on_midline[multi].mean() > 0.9


def test_part_label_map(template):
    from animallift.canon.parts import PART_NAMES
    labels = template.part_label_map(256)
    present = set(np.unique(labels)) - {-1}
    assert present == set(range(len(PART_NAMES)))
    assert (labels >= 0).mean() > 0.5


def test_uv_cell_lookup_hits_surface(template):
    face, bary, valid = template.uv_cell_lookup(64)
    assert valid.mean() > 0.5
    assert np.allclose(bary[valid].sum(axis=1), 1.0, atol=1e-5)
    assert np.all(bary[valid] > -1e-5)
    pos = template.position_map(64)
    assert np.isfinite(pos[valid]).all() and np.isnan(pos[~valid]).all()
