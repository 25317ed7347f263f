"""The typed parts an asset is built from: what the geometry, fur, texture and photo_fit stages return.

Each is a frozen dataclass of arrays (:func:`animallift.fields.array` gives dtype and shape: the stage's output
contract and what its cache entry stores); USD export, evaluation and training read the fields by name. The
recognizer's part is :class:`animallift.recognize.recognition.Recognition`, the strands'
:class:`animallift.fur.strand_rebuild.Strands`.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.fields import array


@dataclass(frozen=True)
class Geometry:
    """The canonical mesh on the template's topology: canonical frame (zero pose), metres."""

    vertices: np.ndarray = array("float32", "N", 3)
    joints: np.ndarray = array("float32", 35, 3)
    head_species_probs: np.ndarray | None = array(
        "float32", 6, optional=True, doc="the geometry head's own species classifier (canon.morphology.SPECIES "
                                         "order), when the model has one")
    prior_gate: np.ndarray | None = array("float32", 1, optional=True,
                                          doc="shape_prior learned: how much of the shape came from the breed prior")


@dataclass(frozen=True)
class Groom:
    """UV fur maps: root-relative strand offsets (metres, canonical frame) and child strands per guide."""

    offsets: np.ndarray = array("float32", "H", "W", "S", 3)
    density: np.ndarray = array("float32", "H", "W")


@dataclass(frozen=True)
class Texture:
    """The UV texture, sRGB (contracts.md UV convention)."""

    rgb: np.ndarray = array("uint8", "H", "W", 3)


@dataclass(frozen=True)
class CameraFit:
    """The asset's body fitted to the photo's animal mask (:func:`animallift.fit.fitter.fit_photo`)."""

    image_size: np.ndarray = array("int64", 2, doc="W, H of the photo")
    K: np.ndarray = array("float64", 3, 3, doc="intrinsics, photo pixels (centre of pixel c at c + 0.5)")
    canonical_to_camera: np.ndarray = array("float64", 4, 4, doc="x_cam = M [x,y,z,1], canonical frame → OpenCV "
                                                                 "camera")
    iou: float = array("float32", doc="hard silhouette IoU against the recognizer's mask")
    pose: np.ndarray = array("float32", 35, 3, doc="SMAL axis-angle, canonical frame")
    trans: np.ndarray = array("float32", 3, doc="root translation, metres, canonical frame")
