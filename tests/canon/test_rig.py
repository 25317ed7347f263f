import numpy as np
import trimesh

from animallift.canon.lbs import axis_angle_to_matrix_np, lbs, lbs_np, skinning_transforms_np
from animallift.canon.skeleton import JOINT_INDEX, JOINT_NAMES, PARENTS, joint_paths

SMAL_PARENTS = [-1, 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 6, 11, 12, 13, 6, 15, 0, 17, 18, 19, 0, 21, 22, 23,
                0, 25, 26, 27, 28, 29, 30, 16, 16, 16]


def test_skeleton_is_smal(template):
    assert len(JOINT_NAMES) == 35 and list(PARENTS) == SMAL_PARENTS
    assert list(template.parents) == SMAL_PARENTS
    assert JOINT_NAMES[7] == "LLeg1" and JOINT_NAMES[25] == "Tail1" and JOINT_NAMES[33] == "LEar"
    assert len(set(joint_paths())) == 35


def test_joints_inside_mesh_and_left_is_plus_y(template):
    m = trimesh.Trimesh(template.vertices, template.faces, process=False)
    assert m.contains(template.joints.astype(np.float64)).all()
    j = template.joints
    for left, right in (("LLeg1", "RLeg1"), ("LLegBack2", "RLegBack2"), ("LEar", "REar")):
        assert j[JOINT_INDEX[left], 1] > 0 > j[JOINT_INDEX[right], 1]
    assert j[JOINT_INDEX["Head"], 0] > j[JOINT_INDEX["root"], 0] > j[JOINT_INDEX["Tail7"], 0]


def test_regressor_follows_shape(template):
    from animallift.canon.morphology import preset
    v, jnt = template.shape(preset("bear"))
    assert np.allclose(jnt, template.regress_joints(v), atol=1e-5)
    m = trimesh.Trimesh(v, template.faces, process=False)
    assert m.contains(jnt.astype(np.float64)).mean() >= 34 / 35


def test_skin_weights(template):
    w = template.skin_weights
    assert template.skin_indices.shape[1] <= 4
    assert np.all(w >= 0) and np.allclose(w.sum(axis=1), 1.0, atol=1e-5)
    dense = template.dense_weights()
    e = np.unique(np.sort(template.faces[:, [0, 1, 1, 2, 2, 0]].reshape(-1, 2), axis=1), axis=0)
    jump = np.abs(dense[e[:, 0]] - dense[e[:, 1]]).max(axis=1)
    assert np.percentile(jump, 99) < 0.25  # smooth: neighbours agree
    # no left limb weight on the right side
    left = [JOINT_INDEX[n] for n in JOINT_NAMES if n.startswith("L")]
    assert dense[template.vertices[:, 1] < -0.03][:, left].max() < 1e-3


def test_zero_pose_is_identity(template):
    v = lbs_np(template.vertices, template.dense_weights(), template.joints, np.zeros((35, 3)))
    assert np.abs(v - template.vertices).max() < 1e-6


def _explicit_chain(joints, pose, point, joint):
    """World transform of ``joint`` by walking up the chain and composing rotations about rest positions."""
    chain = []
    j = joint
    while j >= 0:
        chain.append(j)
        j = PARENTS[j]
    x = point.astype(np.float64)
    for j in chain:  # child first: rotate about each joint's rest position, then the parents'
        x = axis_angle_to_matrix_np(pose[j]) @ (x - joints[j]) + joints[j]
    return x


def test_lbs_matches_explicit_chain_and_torch(template):
    rng = np.random.default_rng(3)
    W = template.dense_weights()
    for _ in range(3):
        pose = rng.normal(0, 0.4, size=(35, 3))
        trans = rng.normal(0, 0.1, size=3)
        v = lbs_np(template.vertices, W, template.joints, pose, trans)
        for vid in rng.choice(template.num_vertices, 20, replace=False):
            expect = sum(W[vid, j] * _explicit_chain(template.joints, pose, template.vertices[vid], j)
                         for j in np.flatnonzero(W[vid]))
            assert np.allclose(v[vid], expect + trans, atol=1e-5)
        import torch
        vt = lbs(torch.tensor(template.vertices, dtype=torch.float64), torch.tensor(W, dtype=torch.float64),
                 torch.tensor(template.joints, dtype=torch.float64), torch.tensor(pose), torch.tensor(trans))
        assert np.allclose(vt.numpy(), v, atol=1e-5)


def test_lbs_broadcasts_batches_without_importing_sympy(template):
    """A batch of poses over one skeleton poses each like the unbatched call; the batch shape comes from
    numpy's rule, so a run does not pay torch.broadcast_shapes' import of torch._refs and sympy (~1 s)."""
    import subprocess
    import sys

    import torch

    rng = np.random.default_rng(5)
    W = torch.tensor(template.dense_weights(), dtype=torch.float64)
    v0 = torch.tensor(template.vertices, dtype=torch.float64)
    j0 = torch.tensor(template.joints, dtype=torch.float64)
    poses = torch.tensor(rng.normal(0, 0.3, size=(2, 35, 3)))
    batched = lbs(v0, W, j0, poses)
    assert batched.shape == (2,) + tuple(v0.shape)
    for b in range(2):
        assert torch.allclose(batched[b], lbs(v0, W, j0, poses[b]), atol=1e-12)
    code = ("import sys, torch\nfrom animallift.canon.lbs import lbs\n"
            "lbs(torch.zeros(4, 3), torch.full((4, 35), 1 / 35), torch.zeros(35, 3), torch.zeros(2, 35, 3))\n"
            "print('sympy' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_sixty_degree_bends_keep_volume(template):
    W = template.dense_weights()
    tri = template.vertices[template.faces].astype(np.float64)
    n0 = np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0])
    vol0 = trimesh.Trimesh(template.vertices, template.faces, process=False).volume
    for joint, axis in (("LLeg2", (0, 1, 0)), ("RLegBack2", (0, -1, 0)), ("Neck", (0, 1, 0)), ("Tail2", (0, 0, 1))):
        pose = np.zeros((35, 3))
        pose[JOINT_INDEX[joint]] = np.deg2rad(60) * np.asarray(axis, float)
        v = lbs_np(template.vertices, W, template.joints, pose)
        vol = trimesh.Trimesh(v, template.faces, process=False).volume
        assert abs(vol - vol0) / vol0 < 0.05, joint
        A = skinning_transforms_np(template.joints, pose)
        R = np.einsum("nj,jab->nab", W, A[:, :3, :3])[template.faces].mean(axis=1)
        t = v[template.faces].astype(np.float64)
        n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
        assert (np.einsum("fa,fa->f", n, np.einsum("fab,fb->fa", R, n0)) <= 0).sum() == 0, joint


def test_template_joints_are_exact_sums_the_same_on_every_cpu():
    """The template's joints are R · V with exactly rounded sums: no BLAS kernel (chosen per CPU) decides the last
    bit. A sum whose naive float evaluation loses a term shows the difference."""
    from animallift.canon.template import _exact_regress

    R = np.array([[1.0, 1.0, -1.0, 0.0]])
    V = np.array([[1e16], [1.0], [1e16], [5.0]])
    assert _exact_regress(R, V)[0, 0] == 1.0  # left to right in floats: (1e16 + 1) - 1e16 = 0
    rng = np.random.default_rng(0)
    R = rng.random((5, 40)) * (rng.random((5, 40)) < 0.2)
    V = rng.normal(size=(40, 3))
    assert np.allclose(_exact_regress(R, V), R @ V, rtol=0, atol=1e-12)
