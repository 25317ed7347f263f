import numpy as np
import pytest

from animallift.fur.strand_rebuild import rebuild_strands, root_skin_weights
from animallift.usd.toy import toy_animal, toy_fur_maps

from usd_helpers import FUR_RES, STRAND_POINTS


@pytest.fixture(scope="session")
def animal():
    return toy_animal(subdivisions=3)


@pytest.fixture(scope="session")
def strands(animal):
    offsets, density, mask = toy_fur_maps(FUR_RES, STRAND_POINTS, seed=0)
    return rebuild_strands(animal.uv_cell_lookup(FUR_RES), animal.vertices, animal.faces, offsets, density, mask,
                           uv=animal.uv, uv_faces=animal.uv_faces)


@pytest.fixture(scope="session")
def root_skin(animal, strands):
    return root_skin_weights(strands.face, strands.bary, animal.faces, animal.skin_indices, animal.skin_weights,
                             num_joints=35)


@pytest.fixture(scope="session")
def tail_wag():
    """5 frames bending the tail and turning the head; canonical axis-angle [5,35,3], trans [5,3]."""
    pose = np.zeros((5, 35, 3))
    pose[:, 25, 2] = np.linspace(0.0, 0.9, 5)    # Tail1 about +Z
    pose[:, 16, 2] = np.linspace(0.0, -0.5, 5)   # Head
    pose[:, 0, 2] = np.linspace(0.0, 0.3, 5)     # root yaw
    trans = np.stack([np.linspace(0, 0.2, 5), np.zeros(5), np.zeros(5)], axis=1)
    return pose, trans


@pytest.fixture(scope="session")
def template():
    """The canonical template (animallift.canon.template), skipped if that module is not importable."""
    mod = pytest.importorskip("animallift.canon.template")
    return mod.load_template()


@pytest.fixture(scope="session")
def template_animal(template):
    """The template in ToyAnimal's shape (with a procedural texture), so the same tests run on both."""
    from animallift.usd.toy import ToyAnimal
    ys, xs = np.mgrid[0:64, 0:64] / 63.0
    texture = np.stack([0.5 + 0.3 * xs, 0.4 + 0.2 * ys, 0.3 + 0.0 * xs], -1).astype(np.float32)
    return ToyAnimal(vertices=template.vertices, faces=template.faces, uv=template.uv, uv_faces=template.uv_faces,
                     joints=template.joints, parents=template.parents, skin_indices=template.skin_indices,
                     skin_weights=template.skin_weights, texture=texture)
