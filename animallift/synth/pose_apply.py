"""Apply a SMAL pose to a skinned mesh and to its fur: LBS, ground placement, rigid per-root strand posing.

Frame: canonical (+X forward, +Y left, +Z up, metres); the ground is z = 0.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.canon.lbs import joint_transforms_np, skinning_transforms_np
from animallift.canon.skeleton import JOINT_INDEX
from animallift.synth.pose_limits import clamp

# planted-limb flexion pattern per paw (order LF, RF, LH, RH): the middle joint flexes by k, the joints above
# and below take ∓k/2, so the limb shortens while the paw keeps its orientation (the pattern sums to zero).
_LIMBS = tuple(
    ([JOINT_INDEX[side + s] for s in chain], JOINT_INDEX[side + foot], pattern)
    for side, chain, foot, pattern in (
        ("L", ("Leg1", "Leg2", "Leg3"), "Foot", (0.5, -1.0, 0.5)),
        ("R", ("Leg1", "Leg2", "Leg3"), "Foot", (0.5, -1.0, 0.5)),
        ("L", ("LegBack1", "LegBack2", "LegBack3"), "FootBack", (-0.5, 1.0, -0.5)),
        ("R", ("LegBack1", "LegBack2", "LegBack3"), "FootBack", (-0.5, 1.0, -0.5)),
    )
)


@dataclass(frozen=True)
class PosedMesh:
    """A posed, grounded mesh.

    pose        float32 [35, 3]    the applied pose (after :func:`plant_feet`)
    vertices    float32 [N, 3]     posed vertices including ``trans``
    joints      float32 [35, 3]    posed joint positions including ``trans``
    transforms  float64 [35, 4, 4] skinning transforms (rest -> posed, without ``trans``)
    trans       float32 [3]        SMAL translation that puts the lowest vertex on z = 0 (+ bob)
    """

    pose: np.ndarray
    vertices: np.ndarray
    joints: np.ndarray
    transforms: np.ndarray
    trans: np.ndarray


def _foot_positions(joints: np.ndarray, pose: np.ndarray) -> np.ndarray:
    t = joint_transforms_np(joints, pose)[:, :3, 3]
    return np.stack([t[foot] for _, foot, _ in _LIMBS])


def _foot_heights(joints: np.ndarray, pose: np.ndarray) -> np.ndarray:
    return _foot_positions(joints, pose)[:, 2]


def _level_pitch(pose: np.ndarray, joints: np.ndarray, contacts: np.ndarray) -> np.ndarray:
    """Pitch the root (y) so the planted front and hind paws are level on average: on flat ground the body's
    pitch follows from the legs, and flexing legs to absorb a pitch error would crouch the animal."""
    front, hind = contacts[:2], contacts[2:]
    if not (front.any() and hind.any()):
        return pose
    pose = pose.copy()
    for _ in range(3):  # the rotation about the root also moves the paws forward/back: iterate
        p = _foot_positions(joints, pose)
        f, h = p[:2][front].mean(axis=0), p[2:][hind].mean(axis=0)
        pose[0, 1] += np.arctan2(f[2] - h[2], f[0] - h[0])
    return pose


def plant_feet(pose: np.ndarray, joints: np.ndarray, contacts, swing=None, clearance: float = 0.02,
               iters: int = 20) -> np.ndarray:
    """Level the body, then flex limbs so all planted paws end at the same height and swinging paws clear it:
    float32 [35, 3].

    With planted front and hind paws the root pitch is first set so the two groups are level on average.

    ``contacts`` / ``swing``: 4 bools each (LF, RF, LH, RH). The target is the highest planted paw joint (z);
    every lower planted paw is raised to it, and every swinging paw below target + ``clearance`` × rest root
    height is raised to that, by bisection on the limb flexion k ∈ [0, 1.5] rad using the bone lengths of
    ``joints`` [35,3]. After grounding, planted paws touch the ground and no swinging paw goes through it.
    Limbs are separate chains, so all four are solved at once.
    """
    contacts = np.asarray(contacts, dtype=bool)
    swing = np.zeros(4, dtype=bool) if swing is None else np.asarray(swing, dtype=bool) & ~contacts
    pose = np.asarray(pose, dtype=np.float64)
    if contacts.sum() < 2:
        return clamp(pose)
    pose = _level_pitch(pose, joints, contacts)
    z0 = _foot_heights(joints, pose)
    target = np.where(contacts, z0[contacts].max(), z0[contacts].max() + clearance * float(joints[0, 2]))
    todo = (contacts | swing) & (z0 < target - 1e-5)
    lo, hi = np.zeros(4), np.full(4, 1.5)

    def flexed(k: np.ndarray) -> np.ndarray:
        p = pose.copy()
        for leg, (chain, _, pattern) in enumerate(_LIMBS):
            if todo[leg]:
                p[chain, 1] += k[leg] * np.asarray(pattern)
        return clamp(p).astype(np.float64)

    for _ in range(iters):
        mid = 0.5 * (lo + hi)
        below = _foot_heights(joints, flexed(mid)) < target
        lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
    return clamp(flexed(0.5 * (lo + hi)))


def skin(vertices: np.ndarray, weights: np.ndarray, joints: np.ndarray, pose: np.ndarray
         ) -> tuple[np.ndarray, np.ndarray]:
    """LBS without translation: rest ``vertices`` [N,3], dense ``weights`` [N,35], rest ``joints`` [35,3],
    ``pose`` [35,3] axis-angle -> (posed float64 [N,3], skinning transforms float64 [35,4,4])."""
    a = skinning_transforms_np(joints, pose)
    blended = np.einsum("nj,jab->nab", np.asarray(weights, dtype=np.float64), a[:, :3, :])
    v = np.asarray(vertices, dtype=np.float64)
    return np.einsum("nab,nb->na", blended[:, :, :3], v) + blended[:, :, 3], a


def place_on_ground(posed_vertices: np.ndarray, rest_joints: np.ndarray, bob: float = 0.0) -> np.ndarray:
    """SMAL ``trans`` float32 [3] that lifts/lowers ``posed_vertices`` [N,3] so the lowest one touches z = 0, plus
    ``bob`` × the rest root height (joint 0's z) for gait suspension."""
    lift = -float(np.min(np.asarray(posed_vertices)[:, 2])) + float(bob) * float(np.asarray(rest_joints)[0, 2])
    return np.array([0.0, 0.0, lift], dtype=np.float32)


def pose_mesh(vertices: np.ndarray, weights: np.ndarray, joints: np.ndarray, pose: np.ndarray,
              bob: float = 0.0, contacts=None, swing=None) -> PosedMesh:
    """Plant the ``contacts`` paws and lift the ``swing`` paws (see :func:`plant_feet`), skin ``vertices`` [N,3] by ``pose`` [35,3] with dense
    ``weights`` [N,35] and rest ``joints`` [35,3], and ground the result (see :func:`place_on_ground`)."""
    if contacts is not None:
        pose = plant_feet(pose, joints, contacts, swing)
    posed, a = skin(vertices, weights, joints, pose)
    trans = place_on_ground(posed, joints, bob)
    pj = np.einsum("jab,jb->ja", a[:, :3, :3], np.asarray(joints, dtype=np.float64)) + a[:, :3, 3]
    return PosedMesh(pose=np.asarray(pose, dtype=np.float32), vertices=(posed + trans).astype(np.float32), joints=(pj + trans).astype(np.float32),
                     transforms=a, trans=trans)


# ---------------------------------------------------------------- strands
def _orthonormalise(m: np.ndarray) -> np.ndarray:
    """Nearest rotation (polar factor) of each [..., 3, 3] matrix, det = +1."""
    u, _, vt = np.linalg.svd(m)
    d = np.sign(np.linalg.det(u @ vt))
    u[..., :, 2] *= d[..., None]
    return u @ vt


def _face_frames(v: np.ndarray, faces: np.ndarray, root_face: np.ndarray) -> np.ndarray:
    """Orthonormal frame [M,3,3] (columns: edge tangent, bitangent, normal) of each root's face."""
    tri = v[faces[root_face]]  # [M,3,3]
    t = tri[:, 1] - tri[:, 0]
    n = np.cross(t, tri[:, 2] - tri[:, 0])
    t /= np.maximum(np.linalg.norm(t, axis=-1, keepdims=True), 1e-20)
    n /= np.maximum(np.linalg.norm(n, axis=-1, keepdims=True), 1e-20)
    return np.stack([t, np.cross(n, t), n], axis=-1)


def root_points(vertices: np.ndarray, faces: np.ndarray, root_face: np.ndarray, root_bary: np.ndarray) -> np.ndarray:
    """Surface points [M,3] (float64) at barycentric ``root_bary`` [M,3] inside ``root_face`` [M] of a mesh."""
    tri = np.asarray(vertices, dtype=np.float64)[np.asarray(faces)[np.asarray(root_face)]]
    return np.einsum("mk,mkc->mc", np.asarray(root_bary, dtype=np.float64), tri)


def pose_strands(strand_points: np.ndarray, root_face: np.ndarray, root_bary: np.ndarray,
                 rest_vertices: np.ndarray, posed_vertices: np.ndarray, faces: np.ndarray,
                 weights: np.ndarray | None = None, transforms: np.ndarray | None = None) -> np.ndarray:
    """Pose strands rigidly on their roots: float32 [M, P, 3].

    ``strand_points`` [M,P,3] rest-space points (canonical, metres), ``root_face`` int [M] and ``root_bary``
    [M,3] the root's surface location, ``rest_vertices``/``posed_vertices`` [N,3], ``faces`` int [F,3].

    Each strand moves as one rigid body: its offsets from the rest root (the barycentric surface point, so a
    strand whose point 0 is its root keeps it exactly on the posed surface) are rotated by one rotation per
    root and added to the posed root. The rotation is the root's blended LBS rotation (``weights`` [N,35] +
    skinning ``transforms`` [35,4,4], orthonormalised) when both are given — smooth across faces, so
    neighbouring strands turn together — otherwise the rotation between the rest and posed face frames.
    Individual strand points are never skinned (that would bend and stretch hair across joints).
    """
    pts = np.asarray(strand_points, dtype=np.float64)
    root_face = np.asarray(root_face, dtype=np.int64)
    root_bary = np.asarray(root_bary, dtype=np.float64)
    faces = np.asarray(faces, dtype=np.int64)
    if pts.ndim != 3 or pts.shape[-1] != 3 or root_face.shape != pts.shape[:1] or root_bary.shape != (len(pts), 3):
        raise ValueError(f"strand_points must be [M,P,3] with root_face [M], root_bary [M,3]; got "
                         f"{pts.shape}, {root_face.shape}, {root_bary.shape}")
    rest_root = root_points(rest_vertices, faces, root_face, root_bary)
    posed_root = root_points(posed_vertices, faces, root_face, root_bary)
    if weights is not None and transforms is not None:
        w = np.asarray(weights, dtype=np.float64)[faces[root_face]]          # [M,3,35]
        w_root = np.einsum("mk,mkj->mj", root_bary, w)                       # [M,35]
        rot = _orthonormalise(np.einsum("mj,jab->mab", w_root, np.asarray(transforms)[:, :3, :3]))
    else:
        f_rest = _face_frames(np.asarray(rest_vertices, dtype=np.float64), faces, root_face)
        f_posed = _face_frames(np.asarray(posed_vertices, dtype=np.float64), faces, root_face)
        rot = f_posed @ np.swapaxes(f_rest, -1, -2)
    offsets = pts - rest_root[:, None, :]
    return (posed_root[:, None, :] + np.einsum("mab,mpb->mpa", rot, offsets)).astype(np.float32)


def strands_from_offsets(offsets: np.ndarray, mask: np.ndarray, root_face: np.ndarray, root_bary: np.ndarray,
                         vertices: np.ndarray, faces: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Rest-space guide strands from a UV-space groom.

    ``offsets`` [Hf,Wf,S-1,3] root-relative (canonical, metres), ``mask`` bool [Hf,Wf], ``root_face`` int
    [Hf,Wf], ``root_bary`` [Hf,Wf,3], ``vertices`` [N,3] the sample's rest mesh. Returns (points float64
    [M,S,3] with point 0 the root, root_face [M], root_bary [M,3]) for the M valid cells in row-major order.
    """
    m = np.asarray(mask, dtype=bool)
    rf = np.asarray(root_face)[m]
    rb = np.asarray(root_bary, dtype=np.float64)[m]
    roots = root_points(vertices, faces, rf, rb)
    off = np.asarray(offsets, dtype=np.float64)[m]
    pts = np.concatenate([roots[:, None, :], roots[:, None, :] + off], axis=1)
    return pts, rf, rb
