"""Linear blend skinning from SMAL-format poses, vectorised, in numpy and torch.

Pose format (SMAL / BARC / BITE / AniMer): ``pose`` [..., 35, 3] axis-angle (Rodrigues) per joint, row 0 the
global orientation of the root, each other row the rotation relative to the parent; or [..., 35, 3, 3]
rotation matrices. ``trans`` [..., 3] a global translation in metres. Rest rotations are identity
(SMPL-style: world-aligned joint frames, rest bends live in joint positions), so the zero pose is the rest pose.

Frame: the canonical frame of :mod:`animallift.canon.template` (+X forward, +Y left, +Z up, metres).
Both backends accept a batch dimension ``B`` or none.
"""
from __future__ import annotations

import numpy as np

from animallift.canon.skeleton import PARENTS

try:  # torch is a hard dependency of the project, but the numpy path must not need it
    import torch
except ImportError:  # pragma: no cover
    torch = None


# ---------------------------------------------------------------- numpy
def axis_angle_to_matrix_np(aa: np.ndarray) -> np.ndarray:
    """Rodrigues: [..., 3] axis-angle (radians) -> [..., 3, 3] rotation matrices."""
    aa = np.asarray(aa, dtype=np.float64)
    theta = np.linalg.norm(aa, axis=-1, keepdims=True)
    small = theta < 1e-8
    axis = aa / np.where(small, 1.0, theta)
    x, y, z = axis[..., 0], axis[..., 1], axis[..., 2]
    zero = np.zeros_like(x)
    k = np.stack([zero, -z, y, z, zero, -x, -y, x, zero], axis=-1).reshape(aa.shape[:-1] + (3, 3))
    s = np.sin(theta)[..., None]
    c = np.cos(theta)[..., None]
    eye = np.broadcast_to(np.eye(3), k.shape)
    rot = eye + s * k + (1.0 - c) * (k @ k)
    # first-order expansion where the angle is ~0 keeps tiny rotations exact to float precision
    kk = np.stack([zero, -aa[..., 2], aa[..., 1], aa[..., 2], zero, -aa[..., 0], -aa[..., 1], aa[..., 0], zero],
                  axis=-1).reshape(k.shape)
    return np.where(small[..., None], eye + kk, rot)


def _as_rotmats_np(pose: np.ndarray) -> np.ndarray:
    pose = np.asarray(pose, dtype=np.float64)
    if pose.shape[-2:] == (3, 3) and pose.ndim >= 3 and pose.shape[-3] == len(PARENTS):
        return pose
    if pose.shape[-1] != 3 or pose.shape[-2] != len(PARENTS):
        raise ValueError(f"pose must be [..., 35, 3] axis-angle or [..., 35, 3, 3] matrices, got {pose.shape}")
    return axis_angle_to_matrix_np(pose)


def joint_transforms_np(joints: np.ndarray, pose: np.ndarray, parents=PARENTS) -> np.ndarray:
    """World transforms of each joint, [..., 35, 4, 4], for rest joint positions ``joints`` [..., 35, 3].

    G_j = G_parent · [R_j | J_j − J_parent]; the root uses [R_0 | J_0].
    """
    rots = _as_rotmats_np(pose)
    joints = np.asarray(joints, dtype=np.float64)
    batch = np.broadcast_shapes(rots.shape[:-3], joints.shape[:-2])
    rots = np.broadcast_to(rots, batch + rots.shape[-3:])
    joints = np.broadcast_to(joints, batch + joints.shape[-2:])
    n = len(parents)
    world = np.zeros(batch + (n, 4, 4))
    for j in range(n):  # 35 joints: a loop over joints, not over vertices
        local = np.zeros(batch + (4, 4))
        local[..., :3, :3] = rots[..., j, :, :]
        p = parents[j]
        local[..., :3, 3] = joints[..., j, :] - (joints[..., p, :] if p >= 0 else 0.0)
        local[..., 3, 3] = 1.0
        world[..., j, :, :] = local if p < 0 else world[..., p, :, :] @ local
    return world


def skinning_transforms_np(joints: np.ndarray, pose: np.ndarray, parents=PARENTS) -> np.ndarray:
    """Transforms that map rest-space points to posed space, [..., 35, 4, 4] (world · inverse bind)."""
    world = joint_transforms_np(joints, pose, parents)
    joints = np.asarray(joints, dtype=np.float64)
    rel = world.copy()
    rel[..., :3, 3] -= np.einsum("...ij,...j->...i", world[..., :3, :3], np.broadcast_to(joints, world.shape[:-2] + (3,)))
    return rel


def lbs_np(vertices: np.ndarray, weights: np.ndarray, joints: np.ndarray, pose: np.ndarray,
           trans: np.ndarray | None = None, parents=PARENTS) -> np.ndarray:
    """Pose rest ``vertices`` [..., N, 3] with dense ``weights`` [N, 35]; returns [..., N, 3] (float32).

    ``joints`` [..., 35, 3] rest joint positions, ``pose`` [..., 35, 3] axis-angle or [..., 35, 3, 3].
    """
    a = skinning_transforms_np(joints, pose, parents)
    weights = np.asarray(weights, dtype=np.float64)
    blended = np.einsum("nj,...jab->...nab", weights, a[..., :3, :])  # [..., N, 3, 4]
    v = np.asarray(vertices, dtype=np.float64)
    out = np.einsum("...nab,...nb->...na", blended[..., :3], v) + blended[..., 3]
    if trans is not None:
        out = out + np.asarray(trans, dtype=np.float64)[..., None, :]
    return out.astype(np.float32)


def sparse_to_dense_weights(indices: np.ndarray, values: np.ndarray, num_joints: int = len(PARENTS)) -> np.ndarray:
    """[N, K] joint indices + [N, K] weights -> dense [N, num_joints] float32."""
    n = indices.shape[0]
    dense = np.zeros((n, num_joints), dtype=np.float32)
    np.add.at(dense, (np.repeat(np.arange(n), indices.shape[1]), indices.reshape(-1)), values.reshape(-1))
    return dense


# ---------------------------------------------------------------- torch
def axis_angle_to_matrix(aa: "torch.Tensor") -> "torch.Tensor":
    """Rodrigues in torch: [..., 3] -> [..., 3, 3]; differentiable, safe at zero angle."""
    theta2 = (aa * aa).sum(-1, keepdim=True)
    theta = torch.sqrt(theta2 + 1e-16)
    axis = aa / theta
    x, y, z = axis.unbind(-1)
    zero = torch.zeros_like(x)
    k = torch.stack([zero, -z, y, z, zero, -x, -y, x, zero], dim=-1).reshape(aa.shape[:-1] + (3, 3))
    s = torch.sin(theta)[..., None]
    c = torch.cos(theta)[..., None]
    eye = torch.eye(3, dtype=aa.dtype, device=aa.device).expand(k.shape)
    return eye + s * k + (1.0 - c) * (k @ k)


def lbs(vertices: "torch.Tensor", weights: "torch.Tensor", joints: "torch.Tensor", pose: "torch.Tensor",
        trans: "torch.Tensor | None" = None, parents=PARENTS) -> "torch.Tensor":
    """Torch twin of :func:`lbs_np` (same shapes, differentiable in vertices, joints and pose)."""
    if pose.shape[-1] == 3 and pose.shape[-2] == len(parents):
        rots = axis_angle_to_matrix(pose)
    else:
        rots = pose
    # numpy's broadcast rule, not torch.broadcast_shapes: that imports torch._refs and sympy (~1 s per process)
    batch = torch.Size(np.broadcast_shapes(tuple(rots.shape[:-3]), tuple(joints.shape[:-2])))
    rots = rots.expand(batch + rots.shape[-3:])
    joints = joints.expand(batch + joints.shape[-2:])
    rel_j = joints.clone()
    par = torch.as_tensor([max(p, 0) for p in parents], device=joints.device)
    rel_j = joints - joints[..., par, :] * (torch.as_tensor(parents, device=joints.device) >= 0)[:, None].to(joints.dtype)
    world_r: list = []
    world_t: list = []
    for j, p in enumerate(parents):
        if p < 0:
            world_r.append(rots[..., j, :, :])
            world_t.append(rel_j[..., j, :])
        else:
            world_r.append(world_r[p] @ rots[..., j, :, :])
            world_t.append((world_r[p] @ rel_j[..., j, :, None])[..., 0] + world_t[p])
    r = torch.stack(world_r, dim=-3)  # [..., 35, 3, 3]
    t = torch.stack(world_t, dim=-2)  # [..., 35, 3]
    t = t - (r @ joints[..., None])[..., 0]
    blended_r = torch.einsum("nj,...jab->...nab", weights.to(r.dtype), r)
    blended_t = torch.einsum("nj,...ja->...na", weights.to(r.dtype), t)
    out = (blended_r @ vertices[..., None])[..., 0] + blended_t
    if trans is not None:
        out = out + trans[..., None, :]
    return out
