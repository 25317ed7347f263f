"""Pose pool: finite, within limits, zero pose = rest, left = +Y, gait structure, strands ride rigidly."""
from __future__ import annotations

import numpy as np
import pytest

from animallift.canon.lbs import joint_transforms_np, lbs_np
from animallift.canon.skeleton import JOINT_INDEX, NUM_JOINTS
from animallift.errors import InputError
from animallift.synth import pose_limits
from animallift.synth.pose_apply import pose_mesh, pose_strands, root_points, skin, strands_from_offsets
from animallift.synth.pose_rig import reference_joints, stick_mesh
from animallift.synth.poses import CATEGORIES, POSES, pose_pool, sample_pose


def _template_rig():
    try:
        from animallift.canon.template import load_template
    except ImportError:
        pytest.skip("canonical template not built yet")
    t = load_template()
    return np.asarray(t.joints), np.asarray(t.vertices), t.dense_weights(), np.asarray(t.faces)


def _reference_rig():
    j = reference_joints()
    v, f, w = stick_mesh(j)
    return j, v, w, f


RIGS = {"reference": _reference_rig, "template": _template_rig}


@pytest.mark.parametrize("species", CATEGORIES)
def test_every_pose_is_finite_and_within_limits(species):
    for name, make in POSES.items():
        for seed in range(8):
            p = make(np.random.default_rng(seed), species)
            assert p.name == name
            assert p.pose.shape == (NUM_JOINTS, 3) and p.pose.dtype == np.float32
            assert np.isfinite(p.pose).all() and np.isfinite(p.bob)
            assert pose_limits.within_limits(p.pose), f"{species}/{name} seed {seed} outside the limit table"


def test_poses_are_seeded_and_varied():
    a = [sample_pose(np.random.default_rng(7), "dog").pose for _ in range(2)]
    assert np.array_equal(a[0], a[1])
    pool = pose_pool("wolf", 40, seed=3)
    assert {p.name for p in pool} >= {"stand", "walk", "trot", "sit"}
    assert np.array_equal(pool[5].pose, pose_pool("wolf", 40, seed=3)[5].pose)
    assert not np.array_equal(pool[5].pose, pose_pool("wolf", 40, seed=4)[5].pose)


def test_unknown_species_is_a_user_error():
    with pytest.raises(InputError, match="unknown species 'horse'"):
        POSES["stand"](np.random.default_rng(0), "horse")


def test_clamp_and_perturb_respect_limits():
    wild = np.random.default_rng(0).normal(0.0, 5.0, (NUM_JOINTS, 3))
    assert not pose_limits.within_limits(wild)
    assert pose_limits.within_limits(pose_limits.clamp(wild))
    p = pose_limits.perturb(np.zeros((NUM_JOINTS, 3)), np.random.default_rng(1), scale=50.0)
    assert pose_limits.within_limits(p)
    # mirrored limits: right-side x/z ranges are the negated left ones
    l, r = JOINT_INDEX["LLeg1"], JOINT_INDEX["RLeg1"]
    assert np.allclose(pose_limits.LIMITS[r, 0], -pose_limits.LIMITS[l, 0, ::-1])
    assert np.allclose(pose_limits.LIMITS[r, 1], pose_limits.LIMITS[l, 1])


@pytest.mark.parametrize("rig", sorted(RIGS))
def test_zero_pose_is_rest(rig):
    j, v, w, _ = RIGS[rig]()
    rest = POSES["rest"](np.random.default_rng(0), "dog")
    assert not rest.pose.any()
    assert np.allclose(lbs_np(v, w, j, rest.pose), v, atol=1e-5)
    g = joint_transforms_np(j, rest.pose)
    assert np.allclose(g[:, :3, 3], j, atol=1e-6) and np.allclose(g[:, :3, :3], np.eye(3), atol=1e-9)


@pytest.mark.parametrize("rig", sorted(RIGS))
def test_raising_left_front_paw_lifts_the_plus_y_paw(rig):
    """LLeg1 (joint 7) protracted (−y) must lift the paw on the +Y side (the animal's left) and leave the right
    paw where it was: left = +Y, and −y at the shoulder swings the leg forward-up."""
    j, v, w, _ = RIGS[rig]()
    lf, rf = JOINT_INDEX["LFoot"], JOINT_INDEX["RFoot"]
    assert j[lf, 1] > 0 > j[rf, 1], "left paw must be on +Y"
    pose = np.zeros((NUM_JOINTS, 3))
    pose[JOINT_INDEX["LLeg1"], 1] = -1.0
    pj = joint_transforms_np(j, pose)[:, :3, 3]
    assert pj[lf, 2] - j[lf, 2] > 0.05 and pj[lf, 0] > j[lf, 0]  # up and forward
    assert np.allclose(pj[rf], j[rf], atol=1e-6)
    # vertices: those skinned to the left lower leg rise; their mean y is on the +Y side
    posed = lbs_np(v, w, j, pose)
    lower = w[:, [JOINT_INDEX["LLeg2"], JOINT_INDEX["LLeg3"], lf]].sum(1) > 0.5
    assert lower.any() and v[lower, 1].mean() > 0 and (posed[lower, 2] - v[lower, 2]).mean() > 0.03


def test_gait_structure():
    """Walk: lateral sequence with duty factor ~0.75 (three paws planted on average); trot: diagonal pairs move
    together (same contact state); planted paws all end on the ground after planting + grounding."""
    j, v, w, _ = _reference_rig()
    feet = [JOINT_INDEX[n] for n in ("LFoot", "RFoot", "LFootBack", "RFootBack")]
    planted = []
    for seed in range(40):
        g = POSES["walk"](np.random.default_rng(seed), "dog")
        assert 0.0 <= g.phase < 1.0
        c = np.array(g.contacts)
        planted.append(c.sum())
        pm = pose_mesh(v, w, j, g.pose, g.bob, g.contacts, g.swing)
        z = pm.joints[feet, 2]
        assert np.ptp(z[c]) < 1e-3 and (z[~c] > z[c].max() - 1e-3).all()
    assert 2.6 < np.mean(planted) < 3.4
    for seed in range(20):
        t = POSES["trot"](np.random.default_rng(seed), "dog")
        lf, rf, lh, rh = t.contacts
        assert lf == rh and rf == lh  # diagonal pairs
        assert np.sum(t.contacts) <= 2


def test_plant_feet_levels_planted_paws():
    from animallift.synth.pose_apply import plant_feet

    j, _, _, _ = _reference_rig()
    feet = [JOINT_INDEX[n] for n in ("LFoot", "RFoot", "LFootBack", "RFootBack")]
    pose = np.zeros((NUM_JOINTS, 3))
    pose[JOINT_INDEX["LLeg1"], 1] = -0.4   # swung forward: this paw rises
    pose[JOINT_INDEX["RLegBack1"], 1] = 0.3
    before = joint_transforms_np(j, pose)[feet, 2, 3]
    planted = plant_feet(pose, j, (True, True, True, True))
    after = joint_transforms_np(j, planted)[feet, 2, 3]
    assert np.ptp(before) > 0.02 and np.ptp(after) < 1e-4
    assert pose_limits.within_limits(planted)


@pytest.mark.parametrize("name", ["stand", "sit", "lie_sternal", "lie_lateral", "walk", "play_bow"])
def test_grounded_pose_touches_ground(name):
    j, v, w, _ = _reference_rig()
    p = POSES[name](np.random.default_rng(2), "dog")
    pm = pose_mesh(v, w, j, p.pose, p.bob, p.contacts, p.swing)
    assert abs(pm.vertices[:, 2].min() - p.bob * j[0, 2]) < 1e-5
    if name.startswith("lie"):  # lying lowers the body (root) well below its standing height
        assert pm.joints[0, 2] < 0.75 * j[0, 2]


@pytest.mark.parametrize("method", ["lbs", "face"])
def test_strands_ride_rigidly_on_their_roots(method):
    j, v, w, f = _reference_rig()
    rng = np.random.default_rng(0)
    m, p = 300, 6
    faces = rng.integers(0, len(f), m)
    bary = rng.dirichlet(np.ones(3), m)
    roots = root_points(v, f, faces, bary)
    dirs = rng.normal(size=(m, 3))
    dirs /= np.linalg.norm(dirs, axis=1, keepdims=True)
    pts = roots[:, None] + np.linspace(0, 0.03, p)[None, :, None] * dirs[:, None] + \
        np.linspace(0, 0.004, p)[None, :, None] ** 2 * 50 * rng.normal(size=(m, 1, 3))
    pose = POSES["sit"](np.random.default_rng(1), "dog").pose
    posed_v, a = skin(v, w, j, pose)
    kw = {"weights": w, "transforms": a} if method == "lbs" else {}
    out = pose_strands(pts, faces, bary, v, posed_v, f, **kw)
    assert out.shape == (m, p, 3) and out.dtype == np.float32
    # the root is the surface point of the posed mesh
    assert np.allclose(out[:, 0], root_points(posed_v, f, faces, bary), atol=1e-6)
    # rigid: all pairwise point distances within each strand preserved
    d_rest = np.linalg.norm(pts[:, :, None] - pts[:, None, :], axis=-1)
    d_posed = np.linalg.norm(out[:, :, None].astype(np.float64) - out[:, None, :], axis=-1)
    assert np.abs(d_rest - d_posed).max() < 1e-5
    # the stick mesh is rigidly skinned, so the strand rotation equals the bone rotation: the tip goes where
    # LBS sends the tip point (exact here; on a smoothly skinned mesh the strand stays rigid instead)
    tips = lbs_np(pts[:, -1], np.asarray(w)[f[faces, 0]], j, pose)
    assert np.abs(out[:, -1] - tips).max() < 1e-4


def test_strands_from_groom_maps():
    j, v, w, f = _reference_rig()
    rng = np.random.default_rng(0)
    hf, s = 8, 5
    mask = rng.random((hf, hf)) < 0.6
    rf = rng.integers(0, len(f), (hf, hf))
    rb = rng.dirichlet(np.ones(3), (hf, hf))
    off = np.cumsum(rng.normal(0, 0.005, (hf, hf, s - 1, 3)), axis=2)
    pts, rfm, rbm = strands_from_offsets(off, mask, rf, rb, v, f)
    assert pts.shape == (mask.sum(), s, 3)
    assert np.allclose(pts[:, 1:] - pts[:, :1], off[mask])
    assert np.allclose(pts[:, 0], root_points(v, f, rf[mask], rb[mask]))
