import numpy as np
import pytest
import trimesh

from animallift.canon.morphology import BREEDS, SPECIES, interpolate, mix, preset, sample, species_mean
from animallift.canon.shape_space import KEY_UNITS, SHAPE_KEY_NAMES

REQUIRED = {"muzzle_length", "ear_size", "ear_pointiness", "ear_droop", "limb_length", "limb_thickness",
            "chest_width", "belly_depth", "neck_length", "head_size", "tail_length", "tail_thickness", "body_length"}


def test_required_keys_exist(template):
    assert REQUIRED <= set(SHAPE_KEY_NAMES)
    assert template.shape_dirs.shape == (len(SHAPE_KEY_NAMES) - 1, template.num_vertices, 3)


def test_keys_move_only_their_regions(template):
    """A key moves only its regions' surface (plus the one-cage-face support of Catmull–Clark smoothing)."""
    from animallift.canon.cage import build_cage
    cage = build_cage()
    cage_regions = np.array(cage.face_region)
    for k, (name, (_, allowed)) in enumerate(KEY_UNITS.items()):
        d = np.linalg.norm(template.shape_dirs[k], axis=1)
        assert d.max() > 1e-3, name  # the key does something
        own = np.array([any(r.startswith(a) for a in allowed) for r in cage_regions])
        near = np.isin(cage.quads, cage.quads[own]).any(axis=1)  # faces sharing a cage vertex with the region
        ok_face = near[template.face_cage]
        touched = np.zeros(template.num_vertices, dtype=bool)
        touched[template.faces[ok_face].reshape(-1)] = True
        assert d[~touched].max(initial=0.0) < 1e-9, name


@pytest.mark.parametrize("species", SPECIES)
def test_every_breed_is_a_valid_animal(template, species):
    for breed in BREEDS[species]:
        v, j = template.shape(preset(species, breed))
        m = trimesh.Trimesh(v, template.faces, process=False)
        assert m.is_watertight and m.volume > 0, breed
        assert abs(v[:, 2].min()) < 0.03, breed


def test_species_sizes_are_plausible(template):
    height = {s: template.shape(species_mean(s))[1][6, 2] for s in SPECIES}  # withers joint height
    assert height["cat"] < height["fox"] < height["dog"] < height["bear"]
    assert height["cat"] < 0.35 and height["bear"] > 0.6


def test_mixing_and_sampling(template):
    a, b = preset("dog", "greyhound"), preset("dog", "bulldog")
    a[-1] = b[-1] = 0.0  # same size: then the shape is exactly linear in the coefficients
    va, vb = template.shape(a)[0], template.shape(b)[0]
    vm = template.shape(interpolate(a, b, 0.5))[0]
    assert np.allclose(vm, 0.5 * (va + vb), atol=1e-5)
    assert np.allclose(mix([a, b], [1, 1]), interpolate(a, b, 0.5))
    s1 = sample("fox", np.random.default_rng(7), template=template)
    s2 = sample("fox", np.random.default_rng(7), template=template)
    assert s1.breed == s2.breed and np.array_equal(s1.vertices, s2.vertices)
    assert s1.vertices.shape == template.vertices.shape and s1.joints.shape == (35, 3)
    with pytest.raises(ValueError, match="unknown species"):
        preset("horse")
