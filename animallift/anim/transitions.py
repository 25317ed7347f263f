"""Clips that are not gaits: idle (a loop), sit-down and lie-down (stand → key pose, then hold).

Key poses come from the pose pool (:data:`animallift.synth.poses.POSES`: ``sit``, ``lie_sternal``), drawn with
the clip's seed. Between two poses every joint rotates along the shortest arc (quaternion slerp per joint) with
a smoothstep ease; each frame is grounded on its lowest skinned vertex.
"""
from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation

from animallift.anim.footlock import lock_feet
from animallift.anim.gaits import _set, carriage
from animallift.anim.rig import Rig, lowest_point
from animallift.synth.pose_limits import clamp
from animallift.synth.poses import POSES, STYLES


def blend_poses(a: np.ndarray, b: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Per-joint slerp from pose ``a`` [35,3] to ``b`` [35,3] (axis-angle) at weights ``w`` [T] → [T,35,3]."""
    ra, rb = Rotation.from_rotvec(np.asarray(a, np.float64)), Rotation.from_rotvec(np.asarray(b, np.float64))
    rel = (ra.inv() * rb).as_rotvec()                                   # [35,3], shortest arc per joint
    out = [(ra * Rotation.from_rotvec(rel * float(wi))).as_rotvec() for wi in np.asarray(w, np.float64)]
    return np.asarray(out)


def _smoothstep(x: np.ndarray) -> np.ndarray:
    x = np.clip(x, 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def _grounded(rig: Rig, poses: np.ndarray) -> np.ndarray:
    z = np.array([-lowest_point(rig, p) for p in poses])
    return np.stack([np.zeros_like(z), np.zeros_like(z), z], axis=1)


def _breathe(p: np.ndarray, t: np.ndarray, period_frames: float) -> np.ndarray:
    """Add a slow breathing rock of the thorax to poses p [T,35,3] at frame indices t."""
    out = np.array(p, dtype=np.float64)
    b = 0.012 * np.sin(2 * np.pi * t / period_frames)
    for name in ("spine1", "spine2"):
        for i, bi in enumerate(b):
            _set(out[i], name, y=float(bi))
    return out


def idle(rig: Rig, *, frames: int, fps: float, species: str, rng: np.random.Generator
         ) -> tuple[np.ndarray, np.ndarray]:
    """Standing idle, loopable: breathing, the head looking around, the tail swaying, one ear flick. Every
    motion has a whole number of periods in the clip, so frame T would repeat frame 0."""
    style = STYLES[species]
    base = carriage(style, rng)
    t = np.arange(frames, dtype=np.float64)
    u = 2 * np.pi * t / frames
    poses = np.repeat(base[None], frames, axis=0)
    yaw = rng.uniform(0.35, 0.6) * np.sin(u + rng.uniform(0, 2 * np.pi)) + 0.15 * np.sin(2 * u + rng.uniform(0, 2 * np.pi))
    pitch = 0.12 * np.sin(2 * u + rng.uniform(0, 2 * np.pi))
    wag = 0.25 * np.sin(max(1, round(frames / fps / 1.5)) * u)
    flick_at = rng.uniform(0.2, 0.8)
    flick = 0.6 * style.ear_mobility * np.exp(-0.5 * ((t / frames - flick_at) * frames / (0.12 * fps)) ** 2)
    ear = "LEar" if rng.random() < 0.5 else "REar"
    for i in range(frames):
        _set(poses[i], "Neck", z=0.6 * yaw[i], y=0.6 * pitch[i])
        _set(poses[i], "Head", z=0.4 * yaw[i], y=0.4 * pitch[i])
        _set(poses[i], "Tail1", z=float(wag[i]))
        _set(poses[i], ear, y=-float(flick[i]))
    breaths = max(1, round(frames / fps / 3.0))                        # ~3 s per breath, whole cycles
    poses = clamp(_breathe(poses, t, frames / breaths))
    return poses.astype(np.float32), _grounded(rig, poses).astype(np.float32)


GROUNDING_PASSES = 3


def settle(rig: Rig, key: str, *, frames: int, fps: float, species: str, rng: np.random.Generator,
           transition_seconds: float = 1.6) -> tuple[np.ndarray, np.ndarray]:
    """Stand, then go down into pose-pool key pose ``key`` ("sit" or "lie_sternal") over
    ``transition_seconds`` (at most 70 % of the clip), then hold it breathing. Not a loop. Every paw stays locked
    on one spot (:func:`animallift.anim.footlock.lock_feet`, continuous IK); every frame is re-grounded on its
    lowest point."""
    style = STYLES[species]
    start = carriage(style, rng)
    target = POSES[key](rng, species).pose
    n_move = max(2, min(int(round(transition_seconds * fps)), int(0.7 * frames)))
    lead = min(int(round(0.15 * fps)), frames - n_move)                 # a short beat standing first
    w = _smoothstep((np.arange(frames) - lead) / (n_move - 1))
    poses = blend_poses(start, target, w)
    t = np.arange(frames, dtype=np.float64)
    poses = clamp(_breathe(poses, t, 3.0 * fps) * 1.0)
    # every paw stays on one spot (stepping the paws during a transition turned joints > 40° a frame on small
    # bodies; sliding them drifted 160-256 mm on the lion): the limbs fold over their locked paws by IK. The lock
    # and the grounding (the lowest point on z = 0: the rump once sitting) are alternated, so the paws end on the
    # ground of the final height, not a frame's earlier one.
    planted = np.ones((frames, 4), bool)
    trans = _grounded(rig, poses)
    locked = poses
    for _ in range(GROUNDING_PASSES):
        locked = lock_feet(rig, poses, trans, planted, loop=False, continuous=True)
        low = np.array([lowest_point(rig, p) for p in locked]) + trans[:, 2]
        trans[:, 2] -= low                                              # re-ground: the lowest point on z = 0
    poses = locked
    return poses.astype(np.float32), trans.astype(np.float32)
