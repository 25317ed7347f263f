"""Morphometrics of a template instance: the figures a breed standard gives, measured on ``t.shape(coeffs)``.

All lengths are metres in the canonical frame (+X forward, +Z up, ground z = 0); ratios are unitless.
Definitions (chosen to match how breed standards and zoology references measure live animals):

* ``shoulder_height``: height at the withers = highest point of the back between chest ring and shoulders.
* ``body_length``: point of shoulder (front of the chest) to point of buttock (rear of the rump, tail excluded).
* ``leg_fraction``: elbow height / shoulder height (elbow = the front legs' LLeg2/RLeg2 joints).
* ``head_length``: occiput (back-of-skull ring centre) to nose tip; ``muzzle_ratio`` = stop→nose / occiput→stop.
* ``skull_width``: widest head breadth / head length (the cephalic index / 100).
* ``ear_size``: ear base → tip along the ear / head length.
* ``tail_length``: tail root → tip along the tail.
* ``mass_kg``: enclosed volume × 1000 kg/m³ (the body density of mammals is ≈ 1.0–1.05 g/cm³; fur not counted).

The fine mesh keeps the cage vertices' indices (Catmull–Clark vertex points come first), so cage landmarks
(body rings, ear/tail rings, nose tip) index the fine vertices directly.
"""
from __future__ import annotations

from dataclasses import asdict, dataclass
from functools import lru_cache

import numpy as np

from animallift.canon.parts import PART_ID
from animallift.canon.skeleton import JOINT_INDEX

TISSUE_DENSITY = 1000.0  # kg / m³
FIGURES = ("shoulder_height", "body_length", "leg_fraction", "head_length", "muzzle_ratio", "skull_width",
           "ear_size", "tail_length", "mass_kg")


@dataclass(frozen=True)
class Morphometrics:
    """Measured figures of one instance (units in the module docstring)."""

    shoulder_height: float
    body_length: float
    leg_fraction: float
    head_length: float
    muzzle_ratio: float
    skull_width: float
    ear_size: float
    tail_length: float
    mass_kg: float

    def to_dict(self) -> dict:
        return asdict(self)


@dataclass(frozen=True)
class _Landmarks:
    back: np.ndarray          # int64 vertex ids of the dorsal torso (withers search)
    chest: np.ndarray         # chest vertices (front of the chest = point of shoulder)
    rump: np.ndarray          # rump vertices (rear = point of buttock)
    rings: np.ndarray         # int64 [17,12] body ring vertices
    nose: np.ndarray          # int64 [4] nose-tip vertices
    ear: np.ndarray           # int64 [R,4] left ear rings (base face corners first)
    tail: np.ndarray          # int64 [T,4] tail rings (root face corners first)


@lru_cache(maxsize=4)
def _landmarks(template) -> _Landmarks:
    from animallift.canon.cage import build_cage

    cage = build_cage()
    nc = len(cage.vertices)
    # vertex points of the cage stay near their cage vertex (smoothing moves them a little; grounding only in z)
    if template.num_vertices <= nc or np.abs(template.vertices[:nc, :2] - cage.vertices[:, :2]).max() > 0.05:
        raise ValueError("template does not keep the cage vertex indices; measure.py needs another landmark map")
    part_of_vertex = np.full(template.num_vertices, -1, dtype=np.int64)
    part_of_vertex[template.faces.reshape(-1)] = np.repeat(template.face_part, 3)
    rings = np.asarray(cage.landmarks["body_rings"], dtype=np.int64)
    # the withers: dorsal torso vertices in front of the ribs (ring 5 centre), behind the neck base
    x5 = template.vertices[rings[5]].mean(axis=0)[0]
    back = np.nonzero((part_of_vertex == PART_ID["back"]) & (template.vertices[:, 0] >= x5))[0]
    return _Landmarks(back=back, chest=np.nonzero(part_of_vertex == PART_ID["chest"])[0],
                      rump=np.nonzero(part_of_vertex == PART_ID["rump"])[0], rings=rings,
                      nose=np.asarray(cage.landmarks["nose_tip"], dtype=np.int64),
                      ear=np.asarray(cage.landmarks["ear_l"], dtype=np.int64),
                      tail=np.asarray(cage.landmarks["tail_rings"], dtype=np.int64))


def _polyline(points: np.ndarray) -> float:
    return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())


def mesh_volume(vertices: np.ndarray, faces: np.ndarray) -> float:
    """Enclosed volume (m³) of a closed, outward-wound triangle mesh (divergence theorem)."""
    v = np.asarray(vertices, dtype=np.float64)
    a, b, c = v[faces[:, 0]], v[faces[:, 1]], v[faces[:, 2]]
    return float(np.einsum("ij,ij->i", a, np.cross(b, c)).sum() / 6.0)


def measure(template, vertices: np.ndarray, joints: np.ndarray) -> Morphometrics:
    """Morphometrics of an instance: ``vertices`` float [N,3], ``joints`` float [35,3] (rest pose, grounded)."""
    lm = _landmarks(template)
    v = np.asarray(vertices, dtype=np.float64)
    j = np.asarray(joints, dtype=np.float64)
    height = float(v[lm.back, 2].max())
    body = float(v[lm.chest, 0].max() - v[lm.rump, 0].min())
    elbow = float(0.5 * (j[JOINT_INDEX["LLeg2"], 2] + j[JOINT_INDEX["RLeg2"], 2]))
    centre = v[lm.rings].mean(axis=1)  # [17,3]
    nose = v[lm.nose].mean(axis=0)
    occiput, stop = centre[11], centre[13]
    head = float(np.linalg.norm(nose - occiput))
    skull = float(np.linalg.norm(stop - occiput))
    muzzle = float(np.linalg.norm(nose - stop))
    breadth = float(np.linalg.norm(v[lm.rings[11:, 3]] - v[lm.rings[11:, 9]], axis=1).max())
    ear = _polyline(v[lm.ear].mean(axis=1))
    tail = _polyline(v[lm.tail].mean(axis=1))
    return Morphometrics(shoulder_height=height, body_length=body, leg_fraction=elbow / height, head_length=head,
                         muzzle_ratio=muzzle / skull, skull_width=breadth / head, ear_size=ear / head,
                         tail_length=tail, mass_kg=TISSUE_DENSITY * mesh_volume(v, template.faces))


def measure_coeffs(template, coeffs) -> Morphometrics:
    """Morphometrics of ``template.shape(coeffs)``."""
    v, j = template.shape(coeffs)
    return measure(template, v, j)
