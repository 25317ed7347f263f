"""Semantic part labels of the canonical surface (ids stored per face and in the UV part-label map).

Textures and grooms key their markings and fur maps on these ids; the order is part of the topology digest.
"""
from __future__ import annotations

import numpy as np

PART_NAMES: tuple[str, ...] = (
    "face", "muzzle", "nose", "jaw", "ear", "neck", "throat", "back", "flank", "belly", "chest", "rump",
    "upper_leg_front", "lower_leg_front", "paw_front", "upper_leg_hind", "lower_leg_hind", "paw_hind",
    "tail", "tail_tip",
)
PART_ID: dict[str, int] = {n: i for i, n in enumerate(PART_NAMES)}

_TOP = {4, 5, 6, 7}
_SIDE = {2, 3, 8, 9}
_BOTTOM = {0, 1, 10, 11}


def cage_face_parts(face_region: list, face_tube: list) -> np.ndarray:
    """Part id per cage face, int16 [Fc], from its region and tube position (ring, angular face)."""
    out = np.empty(len(face_region), dtype=np.int16)
    for f, (region, tube) in enumerate(zip(face_region, face_tube)):
        out[f] = PART_ID[_part(region, tube)]
    return out


def _part(region: str, tube) -> str:
    if region == "nose":
        return "nose"
    if region == "rump":
        return "rump"
    if region.startswith("ear"):
        return "ear"
    if region == "tail_tip":
        return "tail_tip"
    if region == "tail":
        return "tail_tip" if tube[1] >= 8 else "tail"
    if region.startswith("sole_f"):
        return "paw_front"
    if region.startswith("sole_h"):
        return "paw_hind"
    if region.startswith("leg_"):
        front = region.startswith("leg_f")
        k = tube[1]
        level = "upper" if k <= 2 else ("lower" if k <= 4 else "paw")
        if level == "paw":
            return "paw_front" if front else "paw_hind"
        return f"{level}_leg_{'front' if front else 'hind'}"
    r, i = tube[1], tube[2]
    if r <= 7:  # torso
        if i in _TOP:
            return "rump" if r <= 1 else "back"
        if i in _SIDE:
            return "rump" if r == 0 else "flank"
        return "chest" if r >= 5 else "belly"
    if r <= 10:  # neck
        return "throat" if i in _BOTTOM else "neck"
    if r <= 12:
        return "face" if i not in _BOTTOM or r == 11 else "jaw"
    # muzzle rings 13..15: lower third is the jaw
    return "jaw" if i in _BOTTOM else "muzzle"
