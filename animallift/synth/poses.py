"""Procedural SMAL-format pose pool per category: key poses, walk/trot gait phases and overlays.

A pose is SMAL's ``pose`` float32 [35, 3] axis-angle (row 0 the root's global orientation, other rows relative
to the parent) plus a translation. Axis conventions (canonical frame +X fwd, +Y left, +Z up; y = flexion) are
documented in :mod:`animallift.synth.pose_limits`; every pose here is clamped into its limit table.

Poses are authored against the SMAL rest-bone directions of ``../shared/notes/procedural-animals.md`` §1.2
(front legs vertical; femur forward-down ~20°, shank backward-down ~10°, metatarsus vertical; neck/head
horizontal; tail straight back), which the canonical template follows. Heights are not authored: the animal is
put on the ground after skinning by :func:`animallift.synth.pose_apply.place_on_ground`.

``POSES[name](rng, species) -> Pose``; :func:`sample_pose` draws a name by per-category weights.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from animallift.canon.skeleton import JOINT_INDEX, NUM_JOINTS
from animallift.synth.pose_limits import clamp, perturb

CATEGORIES: tuple[str, ...] = ("dog", "cat", "fox", "wolf", "bear", "lion")
FOOT_ORDER: tuple[str, ...] = ("LF", "RF", "LH", "RH")
_FRONT = ("Leg1", "Leg2", "Leg3", "Foot")          # shoulder, elbow, carpus, paw
_HIND = ("LegBack1", "LegBack2", "LegBack3", "FootBack")  # hip, stifle, hock, paw
_TAILS = tuple(f"Tail{i}" for i in range(1, 8))
# legs get little noise in gaits: the gait already structures them, and noise there makes planted paws float
_LEG_MASK = np.array([n[1:] in _FRONT + _HIND for n in JOINT_INDEX], dtype=bool)


@dataclass(frozen=True)
class Pose:
    """One pose sample.

    pose   float32 [35, 3]  SMAL axis-angle, radians, canonical frame.
    bob    float            extra height above the grounded placement, as a fraction of the rest root height
                            (trot suspension); :func:`~animallift.synth.pose_apply.place_on_ground` turns it into
                            metres when it computes the SMAL ``trans`` [3].
    name   str              key pose / gait name (a key of :data:`POSES`).
    phase  float | None     gait cycle phase in [0, 1) for walk/trot, else None.
    contacts tuple[bool]*4  planted paws in :data:`FOOT_ORDER` (LF, RF, LH, RH); planted limbs are flexed onto
                            the ground by :func:`~animallift.synth.pose_apply.plant_feet`.
    swing  tuple[bool]*4    paws in a gait's swing phase (kept clear of the ground by the same function).
    """

    pose: np.ndarray
    name: str
    bob: float = 0.0
    phase: float | None = None
    contacts: tuple[bool, bool, bool, bool] = (False, False, False, False)
    swing: tuple[bool, bool, bool, bool] = (False, False, False, False)


@dataclass(frozen=True)
class SpeciesStyle:
    """Per-category pose tendencies (radians unless noted)."""

    stride: float                    # gait swing amplitude scale (1 = dog)
    tail_base: tuple[float, float]   # Tail1 pitch range, + raises the tail
    tail_curl: tuple[float, float]   # per-segment pitch range Tail2..7
    ear_mobility: float              # ear overlay amplitude scale
    bow: float                       # relative frequency of the play bow


STYLES: dict[str, SpeciesStyle] = {
    "dog": SpeciesStyle(1.0, (-0.4, 0.9), (-0.10, 0.15), 1.0, 1.0),
    "cat": SpeciesStyle(0.9, (0.6, 1.3), (-0.15, 0.25), 1.0, 0.2),
    "fox": SpeciesStyle(1.0, (-0.6, 0.1), (-0.05, 0.10), 0.8, 0.8),
    "wolf": SpeciesStyle(1.0, (-0.7, 0.1), (-0.05, 0.08), 0.8, 0.8),
    "bear": SpeciesStyle(0.7, (-0.2, 0.3), (0.0, 0.0), 0.4, 0.0),
    "lion": SpeciesStyle(0.9, (-1.0, -0.4), (0.05, 0.20), 0.6, 0.2),
}


def _style(species: str) -> SpeciesStyle:
    try:
        return STYLES[species]
    except KeyError:
        from animallift.errors import InputError

        raise InputError(f"unknown species {species!r} for poses; use one of {', '.join(CATEGORIES)}") from None


# ---------------------------------------------------------------- setters
def _set(p: np.ndarray, name: str, x: float | None = None, y: float | None = None, z: float | None = None,
         add: bool = False) -> None:
    """Write (or with ``add`` accumulate) components of joint ``name``; x/z are given for the left side and are
    mirrored (negated) for right-side joints, so callers author one side."""
    j = JOINT_INDEX[name]
    mirror = -1.0 if name.startswith("R") and ("L" + name[1:]) in JOINT_INDEX else 1.0
    for axis, value, sign in ((0, x, mirror), (1, y, 1.0), (2, z, mirror)):
        if value is not None:
            p[j, axis] = p[j, axis] + sign * value if add else sign * value


def _leg(p: np.ndarray, side: str, chain: tuple[str, ...], ys: tuple[float, ...], abduct: float = 0.0) -> None:
    for k, (suffix, y) in enumerate(zip(chain, ys)):
        _set(p, side + suffix, y=y, x=abduct if k == 0 else None)


def _head(p: np.ndarray, yaw: float = 0.0, pitch: float = 0.0, roll: float = 0.0) -> None:
    """Turn the head: yaw (+ left) and pitch (+ nose down) split 60/40 between neck and head; roll on the head."""
    _set(p, "Neck", z=0.6 * yaw, y=0.6 * pitch, add=True)
    _set(p, "Head", z=0.4 * yaw, y=0.4 * pitch, x=roll, add=True)


def _tail(p: np.ndarray, base: float, curl: float, wag: float = 0.0, wag_phase: float = 0.0) -> None:
    """Tail carriage: base pitch at Tail1 (+ up), ``curl`` per distal segment, a travelling wag wave (yaw)."""
    _set(p, "Tail1", y=base, z=wag * np.sin(wag_phase), add=True)
    for k, name in enumerate(_TAILS[1:], start=1):
        _set(p, name, y=curl, z=0.35 * wag * np.sin(wag_phase - 0.6 * k), add=True)


def _ears(p: np.ndarray, rng: np.random.Generator, mobility: float, flick: float = 0.0) -> None:
    """Ear carriage: shared pitch (back/forward), independent splay; ``flick`` flattens one ear back."""
    back = rng.uniform(-0.5, 0.25) * mobility
    for side in ("L", "R"):
        _set(p, side + "Ear", y=back + rng.normal(0.0, 0.08 * mobility), x=-rng.uniform(0.0, 0.3) * mobility,
             add=True)
    if flick:
        _set(p, rng.choice(["LEar", "REar"]), y=-flick, add=True)


def _random_tail(p: np.ndarray, rng: np.random.Generator, st: SpeciesStyle, wag: float = 0.0) -> None:
    _tail(p, rng.uniform(*st.tail_base), rng.uniform(*st.tail_curl), wag, rng.uniform(0.0, 2 * np.pi))


def _finish(p: np.ndarray, rng: np.random.Generator, name: str, noise: float | np.ndarray = 1.0, bob: float = 0.0,
            phase: float | None = None, contacts: tuple[bool, ...] = (False,) * 4,
            swing: tuple[bool, ...] = (False,) * 4) -> Pose:
    return Pose(pose=perturb(p, rng, scale=noise), name=name, bob=float(bob), phase=phase,
                contacts=tuple(bool(c) for c in contacts), swing=tuple(bool(c) for c in swing))


_ALL_DOWN = (True, True, True, True)


# ---------------------------------------------------------------- key poses
def rest(rng: np.random.Generator, species: str) -> Pose:
    """All-zero rotations: the template's rest pose exactly (no noise)."""
    _style(species)
    return Pose(pose=np.zeros((NUM_JOINTS, 3), dtype=np.float32), name="rest")


def _standing(rng: np.random.Generator, species: str) -> np.ndarray:
    st = _style(species)
    p = np.zeros((NUM_JOINTS, 3))
    _set(p, "root", y=rng.normal(0.0, 0.03))
    _head(p, yaw=rng.normal(0.0, 0.2), pitch=rng.uniform(-0.3, 0.25), roll=rng.normal(0.0, 0.05))
    _random_tail(p, rng, st)
    _ears(p, rng, st.ear_mobility)
    return p


def stand(rng: np.random.Generator, species: str) -> Pose:
    return _finish(_standing(rng, species), rng, "stand", contacts=_ALL_DOWN)


def _gait(rng: np.random.Generator, species: str, kind: str) -> Pose:
    """One phase of a walk or trot cycle.

    Each leg has a phase offset and a duty factor DF: stance (u < DF) sweeps the limb linearly from protracted
    (−amp) to retracted (+amp) with the paw kept flat; swing returns it with a cosine ease while the elbow/carpus
    (front) or stifle/hock (hind) flex by sin(π s). Walk: lateral sequence LH→LF→RH→RF a quarter cycle apart,
    DF ≈ 0.75 (three paws down). Trot: diagonal pairs half a cycle apart, DF ≈ 0.45 (short suspension -> bob).

    A straight limb swept by ``ang`` is shorter in height, so planted paws would leave the ground; the pose
    lists its planted paws in ``contacts`` and :func:`~animallift.synth.pose_apply.plant_feet` flexes those
    limbs on the real bone lengths so every planted paw reaches the ground.
    """
    st = _style(species)
    p = _standing(rng, species)
    t = float(rng.random())
    if kind == "walk":
        offsets = {("L", _HIND): 0.0, ("L", _FRONT): 0.25, ("R", _HIND): 0.5, ("R", _FRONT): 0.75}
        df, amp = rng.uniform(0.70, 0.78), 0.30 * st.stride
        flex_front, flex_hind, nod, bob = (0.5, 1.0), (0.5, 0.6), 0.05, 0.0
    else:
        offsets = {("L", _HIND): 0.0, ("R", _FRONT): 0.0, ("R", _HIND): 0.5, ("L", _FRONT): 0.5}
        df, amp = rng.uniform(0.40, 0.50), 0.45 * st.stride
        flex_front, flex_hind, nod = (0.8, 1.4), (0.8, 0.9), 0.03
        # both diagonal pairs are off the ground for tau in [df, 0.5): the body rises and falls (suspension)
        tau = t % 0.5
        bob = 0.02 * float(np.sin(np.pi * (tau - df) / (0.5 - df))) if tau >= df else 0.0
    contacts = [False] * 4
    for (side, chain), off in offsets.items():
        u = (t + off) % 1.0
        if u < df:
            s = u / df
            ang, lift = -amp + 2 * amp * s, 0.0
        else:
            s = (u - df) / (1.0 - df)
            ang, lift = amp - 2 * amp * (0.5 - 0.5 * np.cos(np.pi * s)), float(np.sin(np.pi * s))
        paw = -ang * (1.0 - lift)  # keep the pad flat while the paw is planted
        contacts[FOOT_ORDER.index(side + ("F" if chain is _FRONT else "H"))] = u < df
        if chain is _FRONT:  # elbow folds forward (−y), carpus backward (+y)
            _leg(p, side, chain, (ang, -flex_front[0] * lift, flex_front[1] * lift, paw))
        else:  # stifle folds backward (+y), hock forward (−y)
            _leg(p, side, chain, (ang, flex_hind[0] * lift, -flex_hind[1] * lift, paw))
    # head nods twice per cycle; spine and tail sway once per cycle
    _set(p, "Neck", y=nod * np.sin(4 * np.pi * t), add=True)
    for name in ("spine", "spine1", "spine3"):
        _set(p, name, z=0.03 * np.sin(2 * np.pi * t), add=True)
    _set(p, "Tail1", z=0.12 * np.sin(2 * np.pi * t + 1.0), add=True)
    return _finish(p, rng, kind, noise=np.where(_LEG_MASK, 0.15, 0.5), bob=bob, phase=t,
                   contacts=tuple(contacts), swing=tuple(not c for c in contacts))


def walk(rng: np.random.Generator, species: str) -> Pose:
    return _gait(rng, species, "walk")


def trot(rng: np.random.Generator, species: str) -> Pose:
    return _gait(rng, species, "trot")


def _fold_hind(p: np.ndarray, pitch: float, abduct: float) -> None:
    """Hind legs folded under the body (sitting / sternal lying): thigh forward along the ground (world
    pitch −π/2), shank folded back (+1.3 rad), metatarsus flat forward; ``pitch`` is the root's pitch."""
    femur_rest, tibia_rest = -0.35, 0.19  # rest segment pitches (§1.2 bone directions)
    femur = -np.pi / 2 - femur_rest
    tibia = 1.3 - tibia_rest
    for side in ("L", "R"):
        _leg(p, side, _HIND, (femur - pitch, tibia - femur, -np.pi / 2 - tibia, 0.9), abduct=abduct)


def sit(rng: np.random.Generator, species: str) -> Pose:
    st = _style(species)
    p = np.zeros((NUM_JOINTS, 3))
    pitch = -rng.uniform(0.55, 0.8)  # body rises towards the front
    _set(p, "root", y=pitch)
    for side in ("L", "R"):  # front legs vertical under the chest
        _leg(p, side, _FRONT, (-pitch + rng.normal(0, 0.05), 0.0, 0.0, 0.0))
    _fold_hind(p, pitch, abduct=rng.uniform(0.05, 0.25))
    _head(p, yaw=rng.normal(0.0, 0.3), pitch=-0.6 * pitch + rng.uniform(-0.2, 0.2), roll=rng.normal(0, 0.08))
    # tail lies on the ground, curled to one side
    _tail(p, -0.9 * pitch, rng.uniform(-0.05, 0.1), wag=rng.uniform(-0.8, 0.8), wag_phase=np.pi / 2)
    _ears(p, rng, st.ear_mobility)
    return _finish(p, rng, "sit", noise=0.6, contacts=(True, True, False, False))


def lie_sternal(rng: np.random.Generator, species: str) -> Pose:
    """Belly down ("sphinx"): forearms forward on the ground, hind legs folded under, head up or resting."""
    st = _style(species)
    p = np.zeros((NUM_JOINTS, 3))
    for side in ("L", "R"):
        humerus = rng.uniform(0.5, 0.7)  # elbow behind and below the shoulder
        _leg(p, side, _FRONT, (humerus, -np.pi / 2 - humerus, rng.uniform(0.0, 0.2), 0.0), abduct=0.05)
    _fold_hind(p, 0.0, abduct=rng.uniform(0.15, 0.35))
    _head(p, yaw=rng.normal(0.0, 0.35), pitch=rng.uniform(-0.3, 0.3), roll=rng.normal(0, 0.1))
    _random_tail(p, rng, st)
    _set(p, "Tail1", y=-0.3, add=True)
    _ears(p, rng, st.ear_mobility)
    return _finish(p, rng, "lie_sternal", noise=0.6)


def lie_lateral(rng: np.random.Generator, species: str) -> Pose:
    """Lying on one side (root rolled ~80°), legs loosely extended and stacked, head resting."""
    st = _style(species)
    p = np.zeros((NUM_JOINTS, 3))
    side_sign = rng.choice([-1.0, 1.0])  # +: rolled onto the right side (left side up)
    _set(p, "root", x=side_sign * rng.uniform(1.3, 1.5))
    for side in ("L", "R"):
        up = (side == "L") == (side_sign > 0)  # upper legs lie a little forward and lifted
        _leg(p, side, _FRONT, (rng.uniform(-0.6, 0.1), -rng.uniform(0.0, 0.5), rng.uniform(0.0, 0.4), 0.0),
             abduct=0.15 if up else 0.0)
        _leg(p, side, _HIND, (rng.uniform(-0.6, 0.2), rng.uniform(0.0, 0.6), -rng.uniform(0.0, 0.5), 0.0),
             abduct=0.15 if up else 0.0)
    _set(p, "Neck", x=-0.25 * side_sign)  # head sinks towards the ground
    _head(p, yaw=rng.normal(0.0, 0.2), pitch=rng.uniform(-0.2, 0.3))
    _tail(p, rng.uniform(-0.3, 0.2), rng.uniform(-0.05, 0.05), wag=rng.uniform(-0.5, 0.5), wag_phase=np.pi / 2)
    _ears(p, rng, 0.5 * st.ear_mobility)
    return _finish(p, rng, "lie_lateral", noise=0.6)


def play_bow(rng: np.random.Generator, species: str) -> Pose:
    """Chest down on the forearms, hindquarters up on straight hind legs, tail raised."""
    st = _style(species)
    p = np.zeros((NUM_JOINTS, 3))
    pitch = rng.uniform(0.35, 0.5)  # front end down
    _set(p, "root", y=pitch)
    for side in ("L", "R"):
        _leg(p, side, _HIND, (-pitch + rng.normal(0, 0.05), 0.1, -0.1, 0.0))
        humerus = rng.uniform(0.2, 0.4)
        _leg(p, side, _FRONT, (humerus - pitch, -1.45 - humerus, 0.1, 0.0))
    _head(p, yaw=rng.normal(0.0, 0.2), pitch=-pitch - rng.uniform(0.0, 0.3))
    _tail(p, pitch + rng.uniform(0.3, 0.9), rng.uniform(*st.tail_curl), wag=rng.uniform(0.2, 0.8),
          wag_phase=rng.uniform(0, 2 * np.pi))
    _ears(p, rng, st.ear_mobility)
    return _finish(p, rng, "play_bow", noise=0.5, contacts=(False, False, True, True))


# ---------------------------------------------------------------- overlays on a standing base
def _overlay(name: str, edit: Callable[[np.ndarray, np.random.Generator, SpeciesStyle], None],
             base: Callable[[np.random.Generator, str], np.ndarray] = _standing):
    def make(rng: np.random.Generator, species: str) -> Pose:
        p = base(rng, species)
        edit(p, rng, _style(species))
        return _finish(p, rng, name, noise=0.7, contacts=_ALL_DOWN)

    make.__name__ = name
    make.__doc__ = f"Standing pose with the {name.replace('_', ' ')} overlay."
    return make


def _turn(p, rng, st):
    _head(p, yaw=rng.choice([-1.0, 1.0]) * rng.uniform(0.5, 1.3))


def _tilt(p, rng, st):
    _set(p, "Head", x=rng.choice([-1.0, 1.0]) * rng.uniform(0.3, 0.55), add=True)


def _jaw(p, rng, st):
    _set(p, "Mouth", y=rng.uniform(0.25, 0.7))


def _flick(p, rng, st):
    _ears(p, rng, 0.0, flick=rng.uniform(0.5, 1.0) * max(st.ear_mobility, 0.5))


def _tail_up(p, rng, st):
    _set(p, "Tail1", y=rng.uniform(0.8, 1.4))


def _tail_down(p, rng, st):
    # a hanging tail drops at the base and curves back along its length (and stays clear of the ground)
    _tail(p, 0.0, rng.uniform(0.05, 0.15))
    _set(p, "Tail1", y=-rng.uniform(0.7, 1.1))


def _tail_wag(p, rng, st):
    _tail(p, 0.0, 0.0, wag=rng.uniform(0.5, 1.1), wag_phase=rng.uniform(0, 2 * np.pi))


POSES: dict[str, Callable[[np.random.Generator, str], Pose]] = {
    "rest": rest, "stand": stand, "walk": walk, "trot": trot, "sit": sit,
    "lie_sternal": lie_sternal, "lie_lateral": lie_lateral, "play_bow": play_bow,
    "head_turn": _overlay("head_turn", _turn), "head_tilt": _overlay("head_tilt", _tilt),
    "jaw_open": _overlay("jaw_open", _jaw), "ear_flick": _overlay("ear_flick", _flick),
    "tail_up": _overlay("tail_up", _tail_up), "tail_down": _overlay("tail_down", _tail_down),
    "tail_wag": _overlay("tail_wag", _tail_wag),
}

_BASE_WEIGHTS = {"rest": 0.0, "stand": 2.0, "walk": 3.0, "trot": 2.0, "sit": 1.5, "lie_sternal": 1.0,
                 "lie_lateral": 0.5, "play_bow": 0.4, "head_turn": 1.0, "head_tilt": 0.5, "jaw_open": 0.5,
                 "ear_flick": 0.3, "tail_up": 0.3, "tail_down": 0.3, "tail_wag": 0.3}


def pose_weights(species: str) -> dict[str, float]:
    """Sampling weight per pose name for ``species`` (unnormalised)."""
    st = _style(species)
    w = dict(_BASE_WEIGHTS)
    w["play_bow"] *= st.bow
    if species == "bear":  # bears rarely trot; they amble (walk-like)
        w["trot"] *= 0.3
    return w


def sample_pose(rng: np.random.Generator, species: str, names: tuple[str, ...] | None = None) -> Pose:
    """Draw a pose name by :func:`pose_weights` (restricted to ``names`` if given) and sample it."""
    w = pose_weights(species)
    keys = [k for k in POSES if (names is None or k in names) and (w[k] > 0 or names is not None)]
    prob = np.array([max(w[k], 1e-6) for k in keys], dtype=np.float64)
    name = keys[int(rng.choice(len(keys), p=prob / prob.sum()))]
    return POSES[name](rng, species)


def pose_pool(species: str, n: int, seed: int) -> list[Pose]:
    """``n`` poses for ``species``, deterministic in ``seed``."""
    _style(species)
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), CATEGORIES.index(species)]))
    return [sample_pose(rng, species) for _ in range(n)]


__all__ = ["CATEGORIES", "POSES", "Pose", "STYLES", "SpeciesStyle", "clamp", "pose_pool", "pose_weights",
           "sample_pose"]
