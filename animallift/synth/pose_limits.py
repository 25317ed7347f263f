"""Per-joint rotation limits and joint-limit-respecting random perturbation of SMAL-format poses.

Frame: every joint frame is world-aligned at rest (see :mod:`animallift.canon.lbs`), so the three components of a
joint's axis-angle vector read in the canonical frame (+X forward, +Y animal's left, +Z up):

* x: roll / abduction. For a limb segment hanging down (−Z), +x swings its distal end towards +Y.
* y: flexion / pitch. For a segment hanging down, +y swings its distal end backwards (−X); for a segment pointing
  forward (neck, head, jaw) +y tips it down; for the tail (pointing −X) +y raises it.
* z: yaw / twist. For a segment pointing forward, +z turns it to the animal's left.

Limits are radians per local axis, written for the left side and the midline; right-side joints mirror them
(x and z negate, y is shared). Clamping acts on the axis-angle components, a per-axis approximation that is
exact for single-axis rotations, which is what the key poses use.
"""
from __future__ import annotations

import numpy as np

from animallift.canon.skeleton import JOINT_INDEX, JOINT_NAMES, NUM_JOINTS

_SPINE = {"x": (-0.25, 0.25), "y": (-0.40, 0.40), "z": (-0.35, 0.35)}
_TAIL = {"x": (-0.30, 0.30), "y": (-0.70, 0.70), "z": (-0.70, 0.70)}
_PAW = {"x": (-0.20, 0.20), "y": (-0.90, 0.90), "z": (-0.20, 0.20)}

# name -> {axis: (lo, hi)}; left side + midline only. Ranges are wider than a standing animal needs because the
# key poses (sitting: stifle ~2.3 rad, hock ~−2.7 rad; sternal lying: elbow ~−2.2 rad) use them.
_LIMITS_LEFT: dict[str, dict[str, tuple[float, float]]] = {
    "root": {"x": (-1.75, 1.75), "y": (-1.10, 1.10), "z": (-np.pi, np.pi)},
    "pelvis0": _SPINE, "spine": _SPINE, "spine0": _SPINE, "spine1": _SPINE, "spine2": _SPINE, "spine3": _SPINE,
    # shoulder: −y protracts (paw forward/up), +y retracts
    "LLeg1": {"x": (-0.35, 0.60), "y": (-1.40, 1.20), "z": (-0.40, 0.40)},
    # elbow: flexion folds the forearm forward/up (−y)
    "LLeg2": {"x": (-0.20, 0.20), "y": (-2.40, 0.30), "z": (-0.25, 0.25)},
    # carpus: flexion folds the paw backward/up (+y)
    "LLeg3": {"x": (-0.20, 0.20), "y": (-0.30, 2.00), "z": (-0.20, 0.20)},
    "LFoot": _PAW,
    "Neck": {"x": (-0.50, 0.50), "y": (-1.00, 0.90), "z": (-1.00, 1.00)},
    "Head": {"x": (-0.60, 0.60), "y": (-0.80, 0.80), "z": (-0.70, 0.70)},
    # hip: −y flexes (thigh forward), +y extends
    "LLegBack1": {"x": (-0.30, 0.70), "y": (-1.60, 0.90), "z": (-0.40, 0.40)},
    # stifle: flexion folds the shank backward/up (+y)
    "LLegBack2": {"x": (-0.20, 0.20), "y": (-0.30, 2.50), "z": (-0.25, 0.25)},
    # hock: flexion folds the metatarsus forward/up (−y)
    "LLegBack3": {"x": (-0.20, 0.20), "y": (-2.80, 0.40), "z": (-0.20, 0.20)},
    "LFootBack": _PAW,
    # tail base: +y raises the tail, z wags it
    "Tail1": {"x": (-0.50, 0.50), "y": (-1.50, 1.50), "z": (-1.20, 1.20)},
    "Tail2": _TAIL, "Tail3": _TAIL, "Tail4": _TAIL, "Tail5": _TAIL, "Tail6": _TAIL, "Tail7": _TAIL,
    # lower jaw: +y opens the mouth (jaw tips down)
    "Mouth": {"x": (-0.05, 0.05), "y": (-0.05, 0.80), "z": (-0.10, 0.10)},
    # ears point up: +y tips forward, −y flattens back, −x splays the left ear outward (−x moves a +Z tip to +Y)
    "LEar": {"x": (-0.90, 0.60), "y": (-1.20, 0.50), "z": (-0.80, 0.80)},
}

# Gaussian perturbation std (radians) per joint group, around ~5-15° on spine/root and 15-35° on tail/ears
# (SMALify prior magnitudes, ../shared/notes/procedural-animals.md §5); legs smaller because key poses and
# gaits already carry the structure, and large leg noise makes paws float or sink.
_NOISE_LEFT: dict[str, tuple[float, float, float]] = {
    "root": (0.04, 0.05, 0.10),
    "LLeg1": (0.05, 0.10, 0.05), "LLeg2": (0.03, 0.10, 0.03), "LLeg3": (0.03, 0.10, 0.03), "LFoot": (0.03, 0.10, 0.03),
    "LLegBack1": (0.05, 0.10, 0.05), "LLegBack2": (0.03, 0.10, 0.03), "LLegBack3": (0.03, 0.10, 0.03),
    "LFootBack": (0.03, 0.10, 0.03),
    "Neck": (0.08, 0.12, 0.15), "Head": (0.08, 0.10, 0.12),
    "Tail1": (0.10, 0.25, 0.25),
    "Mouth": (0.0, 0.04, 0.0), "LEar": (0.15, 0.20, 0.15),
}
_NOISE_SPINE = (0.03, 0.04, 0.04)
_NOISE_TAIL = (0.06, 0.12, 0.15)


def _mirror_name(name: str) -> str | None:
    """Left-side joint name -> right-side twin ("LLeg1" -> "RLeg1", "LEar" -> "REar"); None for midline joints."""
    if name.startswith("L") and ("R" + name[1:]) in JOINT_INDEX:
        return "R" + name[1:]
    return None


def _build_limits() -> np.ndarray:
    table = np.zeros((NUM_JOINTS, 3, 2), dtype=np.float64)
    for name, axes in _LIMITS_LEFT.items():
        row = np.array([axes["x"], axes["y"], axes["z"]], dtype=np.float64)
        table[JOINT_INDEX[name]] = row
        twin = _mirror_name(name)
        if twin is not None:
            mirrored = row.copy()
            for a in (0, 2):  # x and z flip sign under the y -> -y mirror
                mirrored[a] = (-row[a, 1], -row[a, 0])
            table[JOINT_INDEX[twin]] = mirrored
    return table


def _build_noise() -> np.ndarray:
    std = np.zeros((NUM_JOINTS, 3), dtype=np.float64)
    for i, name in enumerate(JOINT_NAMES):
        if name.startswith(("pelvis", "spine")):
            std[i] = _NOISE_SPINE
        elif name.startswith("Tail") and name != "Tail1":
            std[i] = _NOISE_TAIL
    for name, s in _NOISE_LEFT.items():
        std[JOINT_INDEX[name]] = s
        twin = _mirror_name(name)
        if twin is not None:
            std[JOINT_INDEX[twin]] = s
    return std


LIMITS: np.ndarray = _build_limits()
"""float64 [35, 3, 2]: (lo, hi) radians per joint and local axis (x, y, z)."""
NOISE_STD: np.ndarray = _build_noise()
"""float64 [35, 3]: default perturbation std, radians."""

assert np.all(LIMITS[..., 0] <= LIMITS[..., 1])
assert np.all(LIMITS[1:, :, 0] <= 0.0) and np.all(LIMITS[1:, :, 1] >= 0.0), "zero (rest) must be inside every limit"


def clamp(pose: np.ndarray) -> np.ndarray:
    """Clamp axis-angle ``pose`` [35, 3] (or [..., 35, 3]) into :data:`LIMITS`; returns float32."""
    pose = np.asarray(pose, dtype=np.float64)
    return np.clip(pose, LIMITS[..., 0], LIMITS[..., 1]).astype(np.float32)


def within_limits(pose: np.ndarray, atol: float = 1e-5) -> bool:
    """True when every component of ``pose`` [..., 35, 3] lies inside :data:`LIMITS` (+ ``atol``)."""
    pose = np.asarray(pose, dtype=np.float64)
    return bool(np.all(pose >= LIMITS[..., 0] - atol) and np.all(pose <= LIMITS[..., 1] + atol))


def perturb(pose: np.ndarray, rng: np.random.Generator, scale: float | np.ndarray = 1.0,
            frozen: tuple[int, ...] = ()) -> np.ndarray:
    """Add Gaussian noise (``scale`` × :data:`NOISE_STD`) to ``pose`` [35, 3] and clamp to the limits.

    ``scale`` is a float or a per-joint float array [35]; ``frozen`` joints keep their value exactly.
    Returns float32 [35, 3].
    """
    scale = np.broadcast_to(np.asarray(scale, dtype=np.float64), (NUM_JOINTS,))[:, None]
    noise = rng.standard_normal((NUM_JOINTS, 3)) * NOISE_STD * scale
    if frozen:
        noise[list(frozen)] = 0.0
    return clamp(np.asarray(pose, dtype=np.float64) + noise)
