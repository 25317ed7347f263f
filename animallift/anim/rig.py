"""The body a clip is generated for, and the placement helpers shared by every generator.

Clips depend on the body: planted paws are flexed onto the ground on the real bone lengths, the height comes
from the lowest skinned vertex, and the forward speed from how fast planted paws sweep back.
Frame: canonical (+X forward, +Y left, +Z up, metres), ground z = 0.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.canon.lbs import joint_transforms_np
from animallift.canon.skeleton import JOINT_INDEX
from animallift.synth.pose_apply import skin

FEET = tuple(JOINT_INDEX[n] for n in ("LFoot", "RFoot", "LFootBack", "RFootBack"))   # LF, RF, LH, RH


@dataclass(frozen=True)
class Rig:
    """vertices float [N,3] rest mesh, weights float [N,35] dense skin weights, joints float [35,3] rest joints."""

    vertices: np.ndarray
    weights: np.ndarray
    joints: np.ndarray

    @classmethod
    def from_sparse(cls, vertices, joints, skin_indices, skin_weights) -> "Rig":
        from animallift.canon.lbs import sparse_to_dense_weights

        return cls(np.asarray(vertices, np.float64), sparse_to_dense_weights(skin_indices, skin_weights, len(joints)),
                   np.asarray(joints, np.float64))

    @property
    def root_height(self) -> float:
        return float(self.joints[0, 2])


def lowest_point(rig: Rig, pose: np.ndarray) -> float:
    """z (metres) of the lowest skinned vertex for ``pose`` [35,3] with zero translation."""
    posed, _ = skin(rig.vertices, rig.weights, rig.joints, pose)
    return float(posed[:, 2].min())


def foot_positions(rig: Rig, poses: np.ndarray) -> np.ndarray:
    """Paw joint positions float64 [T,4,3] (LF, RF, LH, RH) for poses [T,35,3], zero translation."""
    world = joint_transforms_np(rig.joints, np.asarray(poses, np.float64))
    return world[:, list(FEET)][..., :3, 3]
