"""Loopable gait cycles: walk, trot and gallop as SMAL-format pose sequences with root motion.

Each leg has a phase offset and a duty factor DF (the fraction of the cycle its paw is planted). Stance sweeps
the limb linearly from protracted (−amp) to retracted (+amp) with the pad kept flat; swing returns it with a
cosine ease while the elbow/carpus (front) or stifle/hock (hind) flex by sin(π s) — the same leg model as the
pose pool's walk/trot phases (:func:`animallift.synth.poses._gait`), here sampled along one continuous cycle.
Footfalls (../shared/notes/procedural-animals.md §5): walk = lateral sequence LH→LF→RH→RF a quarter cycle apart,
DF ≈ 0.75; trot = diagonal pairs half a cycle apart, DF ≈ 0.45 (short suspension); gallop (transverse) = hind
pair then fore pair, DF ≈ 0.3, with spine flexion (gathered while the hind legs swing forward) and a long
suspension. Planted paws are put on the ground on the body's own bone lengths
(:func:`animallift.synth.pose_apply.plant_feet`); forward speed follows from the planted paws so they do not slide.
Axis conventions of the rotations: :mod:`animallift.synth.pose_limits` (y = flexion, + swings a hanging segment back).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.anim.rig import Rig, foot_positions, lowest_point
from animallift.canon.skeleton import JOINT_INDEX, NUM_JOINTS
from animallift.synth.pose_limits import clamp
from animallift.synth.poses import FOOT_ORDER, STYLES, SpeciesStyle

_FRONT = ("Leg1", "Leg2", "Leg3", "Foot")
_HIND = ("LegBack1", "LegBack2", "LegBack3", "FootBack")
_SPINE = ("pelvis0", "spine", "spine0", "spine1", "spine2", "spine3")
_TAILS = tuple(f"Tail{i}" for i in range(1, 8))


@dataclass(frozen=True)
class Gait:
    """One gait's parameters (radians unless noted)."""

    offsets: tuple[float, float, float, float]   # phase offset per paw, FOOT_ORDER (LF, RF, LH, RH)
    duty: float                                  # duty factor: planted fraction of the cycle
    amp: float                                   # shoulder/hip sweep amplitude (× species stride)
    flex_front: tuple[float, float]              # elbow, carpus flexion at mid-swing
    flex_hind: tuple[float, float]               # stifle, hock flexion at mid-swing
    period: float                                # seconds per cycle (a dog-sized animal)
    nod: float                                   # neck pitch amplitude, twice per cycle
    sway: float                                  # spine yaw amplitude, once per cycle
    bob: float                                   # peak suspension height, fraction of the rest root height
    spine_flex: float = 0.0                      # gallop: spine pitch amplitude (flexed ↔ extended)
    swing: str = "curve"                         # how the foot lock builds the swing (animallift.anim.footlock)
    max_turn: float = 0.3                        # rad per frame: cap on the free swing flexion's peak rate


GAITS: dict[str, Gait] = {
    "walk": Gait((0.25, 0.75, 0.0, 0.5), 0.74, 0.30, (0.5, 1.0), (0.5, 0.6), 1.0, 0.05, 0.03, 0.0),
    "trot": Gait((0.5, 0.0, 0.0, 0.5), 0.45, 0.45, (0.8, 1.4), (0.8, 0.9), 0.6, 0.03, 0.02, 0.02),
    # the gallop's stance is 3 frames at 24 fps: the joint-space swing lets its paws skim the ground at lift-off
    # (lion: 743 mm drift), so it keeps the IK-lifted swing and the wider flexion cap it was tuned with
    "gallop": Gait((0.6, 0.5, 0.0, 0.1), 0.30, 0.60, (1.1, 1.6), (1.0, 1.1), 0.42, 0.08, 0.01, 0.05, 0.12,
                   swing="ik", max_turn=0.6),
}


def _set(p: np.ndarray, name: str, x: float | None = None, y: float | None = None, z: float | None = None) -> None:
    """Add to joint ``name``'s components; x/z are authored for the left side and mirrored for right joints."""
    j = JOINT_INDEX[name]
    mirror = -1.0 if name.startswith("R") and ("L" + name[1:]) in JOINT_INDEX else 1.0
    for axis, value, sign in ((0, x, mirror), (1, y, 1.0), (2, z, mirror)):
        if value is not None:
            p[j, axis] += sign * value


def carriage(style: SpeciesStyle, rng: np.random.Generator) -> np.ndarray:
    """A neutral standing pose [35,3] with the species' tail carriage and a seeded head/ear carriage."""
    p = np.zeros((NUM_JOINTS, 3))
    pitch = rng.uniform(-0.15, 0.1)
    _set(p, "Neck", y=0.6 * pitch)
    _set(p, "Head", y=0.4 * pitch)
    base, curl = float(np.mean(style.tail_base)), float(np.mean(style.tail_curl))
    _set(p, "Tail1", y=base + rng.normal(0.0, 0.05))
    for name in _TAILS[1:]:
        _set(p, name, y=curl)
    back = rng.uniform(-0.2, 0.1) * style.ear_mobility
    for side in ("L", "R"):
        _set(p, side + "Ear", y=back)
    return p


def _airborne_bob(g: Gait, phase: np.ndarray) -> np.ndarray:
    """Suspension lift per phase [T] (fraction of root height): a half-sine over each interval with no paw down."""
    grid = (np.arange(2000) + 0.5) / 2000
    down = np.zeros((len(grid), 4), bool)
    for k, off in enumerate(g.offsets):
        down[:, k] = ((grid + off) % 1.0) < g.duty
    air = ~down.any(axis=1)
    lift = np.zeros(len(grid))
    if air.any() and g.bob > 0:
        # runs of airborne samples on the circle: roll so that the grid starts on the ground
        start = int(np.argmax(~air))
        rolled = np.roll(air, -start)
        idx = np.flatnonzero(np.diff(np.concatenate([[0], rolled.astype(int), [0]])))
        for a, b in zip(idx[::2], idx[1::2]):
            lift[(np.arange(a, b) + start) % len(grid)] = g.bob * np.sin(np.pi * (np.arange(a, b) - a + 0.5) / (b - a))
    return np.interp(phase % 1.0, grid, lift, period=1.0)


def gait_pose(g: Gait, phase: float, style: SpeciesStyle, base: np.ndarray
              ) -> tuple[np.ndarray, tuple[bool, ...], tuple[bool, ...]]:
    """The pose [35,3] at cycle ``phase`` ∈ [0,1) on top of ``base`` [35,3]; returns (pose, contacts, swing)
    with contacts/swing per paw in FOOT_ORDER."""
    p = np.array(base, dtype=np.float64)
    amp = g.amp * style.stride
    contacts = []
    for k, foot in enumerate(FOOT_ORDER):
        side, front = foot[0], foot[1] == "F"
        u = (phase + g.offsets[k]) % 1.0
        if u < g.duty:
            s = u / g.duty
            ang, lift = -amp + 2 * amp * s, 0.0
        else:
            s = (u - g.duty) / (1.0 - g.duty)
            ang, lift = amp - 2 * amp * (0.5 - 0.5 * np.cos(np.pi * s)), float(np.sin(np.pi * s))
        paw = -ang * (1.0 - lift)                       # keep the pad flat while planted
        chain = _FRONT if front else _HIND
        flex = ((-g.flex_front[0], g.flex_front[1]) if front else (g.flex_hind[0], -g.flex_hind[1]))
        for name, y in zip(chain, (ang, flex[0] * lift, flex[1] * lift, paw)):
            _set(p, side + name, y=y)
        contacts.append(u < g.duty)
    two_pi = 2 * np.pi
    _set(p, "Neck", y=g.nod * np.sin(2 * two_pi * phase))
    for name in ("spine", "spine1", "spine3"):
        _set(p, name, z=g.sway * np.sin(two_pi * phase))
    if g.spine_flex:
        # flexed (back rounded, +y on the lumbar joints tips the front down) while the hind legs swing forward
        flexion = g.spine_flex * np.cos(two_pi * (phase - 0.65))
        for name in _SPINE:
            _set(p, name, y=flexion / len(_SPINE) * 2)
        _set(p, "Neck", y=-flexion)                     # keep the head level
    _set(p, "Tail1", z=0.12 * np.sin(two_pi * phase + 1.0))
    return p, tuple(contacts), tuple(not c for c in contacts)


REFERENCE_LEG = 0.43        # m: shoulder/hip height of the canonical template, the body GAITS' periods are for
SWING_CLEARANCE = 0.08      # × leg length: how high a swinging pad is kept at mid-swing


def leg_length(rig: Rig) -> float:
    """Mean rest height of the shoulder and hip joints (metres): the leg length gait timing scales with."""
    return float(np.mean([rig.joints[JOINT_INDEX[n], 2] for n in ("LLeg1", "RLeg1", "LLegBack1", "RLegBack1")]))


def gait_period(name: str, rig: Rig) -> float:
    """Seconds per cycle of gait ``name`` on ``rig``: dynamic similarity (equal Froude number v²/gL) gives
    stride ∝ leg length and speed ∝ √leg, so the period scales with √(leg / reference leg)."""
    return GAITS[name].period * float(np.sqrt(max(leg_length(rig), 1e-3) / REFERENCE_LEG))


def _flex_scale(g: Gait, frames_per_cycle: float) -> float:
    """≤ 1: shrink the swing flexion when a cycle has so few frames that its peak rate (π·flex per swing)
    would turn a joint more than ``g.max_turn`` between frames (0.3 rad for the joint-space swings: the clearance
    flexion and the swing curve come on top, and 0.6 turned cat elbows 46-50° a frame)."""
    swing_frames = (1.0 - g.duty) * frames_per_cycle
    peak = np.pi * max(max(g.flex_front), max(g.flex_hind)) / max(swing_frames, 1e-6)
    return float(min(1.0, g.max_turn / peak))


def gait_cycle(name: str, rig: Rig, *, cycles: int, frames: int, species: str = "dog",
               rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """``cycles`` whole cycles of gait ``name`` in ``frames`` frames → (pose float32 [T,35,3], trans float32 [T,3]).

    Frame T would repeat frame 0 (a loop). Root motion: +X at the mean speed planted paws sweep back, the height
    that puts the highest planted pad on the ground (interpolated across suspension) plus the suspension bob. Planted paws are then locked on their contact's anchor by limb IK (:mod:`animallift.anim.footlock`),
    and a frame whose lowest vertex would still go below the ground is lifted onto it. The swing flexion is
    capped (``Gait.max_turn``) when a cycle has few frames.
    """
    from dataclasses import replace

    from animallift.anim.footlock import lock_feet, pad_heights

    g, style = GAITS[name], STYLES[species]
    scale = _flex_scale(g, frames / cycles)
    if scale < 1.0:
        g = replace(g, flex_front=tuple(scale * f for f in g.flex_front), flex_hind=tuple(scale * f for f in g.flex_hind))
    base = carriage(style, rng)
    phase = cycles * np.arange(frames) / frames
    poses, planted = [], []
    for t in phase:
        p, contacts, _ = gait_pose(g, float(t % 1.0), style, base)
        poses.append(clamp(p))
        planted.append(contacts)
    poses = np.asarray(poses, dtype=np.float64)
    planted = np.asarray(planted, dtype=bool)

    # height: on frames that stand on something, the highest planted pad touches the ground (lower planted paws
    # are then flexed up onto it by the foot lock: always within reach); bridge the airborne frames cyclically
    pad_z = foot_positions(rig, poses)[..., 2] - pad_heights(rig)[None]          # [T,4] pad bottoms, zero trans
    z = np.where(planted.any(axis=1), -np.where(planted, pad_z, -np.inf).max(axis=1), np.nan)
    known = np.flatnonzero(np.isfinite(z))
    if len(known) < frames:
        z = np.interp(np.arange(frames), known, z[known], period=frames)
    z = z + _airborne_bob(g, phase) * rig.root_height

    # speed: planted paws sweep back relative to the root; the body moves forward by the same amount
    feet = foot_positions(rig, poses)[:, :, 0]                         # [T,4] x of each paw
    step = np.roll(feet, -1, axis=0) - feet                             # per-frame change (cyclic)
    both = planted & np.roll(planted, -1, axis=0)
    speed = float(-step[both].mean()) if both.any() else 0.0           # metres per frame
    x = speed * np.arange(frames)
    trans = np.stack([x, np.zeros(frames), z], axis=1)
    poses = lock_feet(rig, poses, trans, planted, loop=True, cycle_shift=np.array([speed * frames, 0.0, 0.0]),
                      clearance=SWING_CLEARANCE * leg_length(rig),
                      swing=g.swing)
    low = np.array([lowest_point(rig, p) for p in poses]) + trans[:, 2]
    trans[:, 2] -= np.minimum(low, 0.0)                                 # nothing goes through the ground
    return poses.astype(np.float32), trans.astype(np.float32)
