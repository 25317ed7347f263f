import numpy as np
import pytest

from animallift.usd.frame import canonical_to_usd, points_to_usd, rotations_to_usd, transforms_to_usd_rows


@pytest.mark.parametrize("up", ["Y", "Z"])
def test_conversion_is_a_proper_rotation_and_points_match_it(up):
    c = canonical_to_usd(up)
    assert np.allclose(c @ c.T, np.eye(3)) and np.isclose(np.linalg.det(c), 1.0)
    p = np.random.default_rng(0).standard_normal((50, 3))
    assert np.allclose(points_to_usd(p, up), p @ c.T, atol=1e-6)


def test_y_up_keeps_forward_and_makes_up_y():
    fwd, left, up = np.eye(3)
    assert np.allclose(points_to_usd(fwd), [1, 0, 0])     # +X forward stays +X
    assert np.allclose(points_to_usd(up), [0, 1, 0])      # canonical up → USD +Y
    assert np.allclose(points_to_usd(left), [0, 0, -1])   # animal's left → −Z (right-handed)


def test_blender_root_rotation_undoes_it():
    # Blender's importer puts world rows [1,0,0],[0,0,-1],[0,1,0] on the root (usd-dcc.md §5)
    blender_root = np.array([[1, 0, 0], [0, 0, -1], [0, 1, 0]], dtype=float)
    assert np.allclose(blender_root @ canonical_to_usd("Y"), np.eye(3))


def test_transforms_are_conjugated_and_transposed_for_usd_rows():
    from scipy.spatial.transform import Rotation
    r = Rotation.from_rotvec([0.3, -0.2, 0.5]).as_matrix()
    m = np.eye(4)
    m[:3, :3], m[:3, 3] = r, [0.1, 0.2, 0.3]
    p = np.array([0.4, -0.1, 0.7])
    rows = transforms_to_usd_rows(m)
    moved_usd = np.append(points_to_usd(p), 1.0) @ rows          # USD row-vector convention
    assert np.allclose(moved_usd[:3], points_to_usd(r @ p + m[:3, 3]), atol=1e-6)
    assert np.allclose(rotations_to_usd(r), canonical_to_usd() @ r @ canonical_to_usd().T)


def test_bad_up_axis():
    with pytest.raises(ValueError, match="up_axis"):
        canonical_to_usd("X")
