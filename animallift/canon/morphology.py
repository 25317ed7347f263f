"""Morphology presets (species → breeds) in the shape space, mixing, and a seeded sampler.

A preset is a sparse dict of shape-key coefficients (units: see animallift.canon.shape_space.KEY_UNITS; ``size``
scales the whole animal by 1 + β). Presets were sculpted by eye against side/front reference proportions.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from animallift.canon.shape_space import SHAPE_KEY_NAMES

SPECIES: tuple[str, ...] = ("dog", "cat", "fox", "wolf", "bear", "lion")

_DOG = {"ear_droop": 1.6, "ear_size": 0.4, "tail_thickness": 0.3}
_CAT = {"size": -0.52, "neck_raise": -0.5, "muzzle_length": -2.3, "muzzle_width": 0.2, "head_size": 1.1, "ear_pointiness": 0.6,
        "ear_size": 0.5, "limb_length": -0.2, "limb_thickness": -0.5, "body_girth": -0.5, "chest_depth": -0.6,
        "chest_width": -0.3, "belly_depth": 0.2, "neck_length": -1.5, "neck_thickness": 0.3, "tail_length": 0.9,
        "tail_thickness": -0.4}
_FOX = {"size": -0.33, "neck_raise": -0.3, "muzzle_length": 0.9, "muzzle_width": -0.7, "ear_size": 1.4, "ear_pointiness": 0.8,
        "limb_length": -0.5, "limb_thickness": -0.8, "body_girth": -0.6, "chest_depth": -0.3, "tail_length": 0.3,
        "tail_thickness": 1.6, "neck_length": -0.6}
_WOLF = {"size": 0.2, "neck_raise": -0.4, "ear_pointiness": 0.5, "ear_size": 0.4, "limb_length": 0.4, "chest_depth": 0.6,
         "body_girth": -0.2, "belly_depth": -0.9, "muzzle_length": 0.5, "tail_thickness": 1.4, "tail_length": -0.3,
         "head_size": 0.3, "neck_thickness": 0.4}
_BEAR = {"size": 0.95, "neck_raise": -1.3, "muzzle_length": -0.5, "muzzle_width": 0.6, "head_size": 0.4, "ear_size": -1.9,
         "ear_pointiness": -1.0, "limb_length": -0.9, "limb_thickness": 2.2, "body_girth": 1.5, "chest_width": 0.8,
         "belly_depth": 0.8, "neck_length": -1.2, "neck_thickness": 1.6, "tail_length": -2.2, "tail_thickness": 0.6,
         "body_length": 0.4}
_LION = {"size": 0.75, "neck_raise": -0.7, "muzzle_length": -1.0, "muzzle_width": 0.6, "head_size": 0.9, "ear_size": -1.6,
         "ear_pointiness": -1.0, "limb_thickness": 1.3, "body_girth": 0.5, "chest_depth": 0.4, "belly_depth": 0.1,
         "neck_thickness": 0.9, "neck_length": -0.6, "tail_length": 1.1, "tail_thickness": -0.4, "body_length": 0.5}


def _with(base: dict, **delta) -> dict:
    out = dict(base)
    for k, v in delta.items():
        out[k] = out.get(k, 0.0) + v
    return out


BREEDS: dict[str, dict[str, dict]] = {
    "dog": {
        "labrador": _with(_DOG, body_girth=0.3),
        "greyhound": _with(_DOG, limb_length=1.0, body_girth=-0.8, chest_depth=1.0, belly_depth=-1.8,
                           muzzle_length=0.8, muzzle_width=-0.6, limb_thickness=-0.8, neck_length=0.5,
                           tail_length=0.4, tail_thickness=-0.9, ear_size=-0.6, ear_droop=-0.4, size=0.05),
        "dachshund": _with(_DOG, limb_length=-2.3, body_length=1.2, muzzle_length=0.6, ear_droop=0.4, ear_size=0.5,
                           size=-0.45, chest_depth=0.5, limb_thickness=0.2),
        "bulldog": _with(_DOG, muzzle_length=-2.4, muzzle_width=1.0, head_size=1.0, chest_width=2.0, limb_length=-1.3,
                         limb_thickness=1.0, body_length=-0.6, neck_length=-1.6, neck_thickness=1.2,
                         tail_length=-1.9, ear_size=-0.8, ear_droop=-0.6, size=-0.3),
        "husky": _with(_DOG, ear_droop=-1.6, ear_pointiness=0.6, ear_size=-0.2, tail_thickness=1.0, body_girth=0.1),
        "german_shepherd": _with(_DOG, ear_droop=-1.6, ear_size=0.4, ear_pointiness=0.5, body_length=0.3, size=0.1,
                                 tail_thickness=0.7),
        "beagle": _with(_DOG, size=-0.35, ear_droop=0.5, ear_size=0.5, limb_length=-0.5, muzzle_length=-0.3),
        "pug": _with(_DOG, size=-0.5, muzzle_length=-2.6, muzzle_width=0.6, head_size=1.2, limb_length=-0.9,
                     body_girth=0.4, ear_size=-0.6, tail_length=-1.8, neck_length=-1.2),
    },
    "cat": {
        "domestic_shorthair": dict(_CAT),
        "maine_coon": _with(_CAT, size=0.1, tail_thickness=0.5, body_girth=0.3, ear_size=0.2),
        "siamese": _with(_CAT, body_girth=-0.3, limb_length=0.3, ear_size=0.6, muzzle_length=0.4),
        "persian": _with(_CAT, muzzle_length=-0.6, body_girth=0.4, limb_length=-0.6, ear_size=-0.6, tail_length=-0.5),
        "british_shorthair": _with(_CAT, body_girth=0.5, head_size=0.3, ear_size=-0.4, limb_thickness=0.4),
    },
    "fox": {
        "red_fox": dict(_FOX),
        "arctic_fox": _with(_FOX, ear_size=-0.8, muzzle_length=-0.5, limb_length=-0.3, body_girth=0.3, size=-0.03),
        "fennec_fox": _with(_FOX, ear_size=2.0, size=-0.25, muzzle_length=-0.4),
        "grey_fox": _with(_FOX, limb_length=-0.1, tail_thickness=-0.3),
    },
    "wolf": {
        "grey_wolf": dict(_WOLF),
        "arctic_wolf": _with(_WOLF, ear_size=-0.4, muzzle_length=-0.3, body_girth=0.3),
        "timber_wolf": _with(_WOLF, size=0.08, limb_length=0.2),
        "coyote": _with(_WOLF, size=-0.2, body_girth=-0.3, ear_size=0.5, muzzle_width=-0.4),
    },
    "bear": {
        "brown_bear": dict(_BEAR),
        "grizzly_bear": _with(_BEAR, size=0.1, body_girth=0.2),
        "polar_bear": _with(_BEAR, size=0.15, neck_length=0.9, head_size=-0.4, muzzle_length=0.6, ear_size=-0.2),
        "black_bear": _with(_BEAR, size=-0.2, muzzle_length=0.3, ear_size=0.5),
        "spectacled_bear": _with(_BEAR, size=-0.25, muzzle_length=-0.3),
    },
    "lion": {
        "lion_male": _with(_LION, head_size=0.2, neck_thickness=0.4),
        "lioness": _with(_LION, size=-0.1, head_size=-0.3, body_girth=-0.3),
        "asiatic_lion": _with(_LION, size=-0.05, belly_depth=0.3),
        "white_lion": _with(_LION, size=0.05),
    },
}


@dataclass(frozen=True)
class ShapeSample:
    """A sampled instance: coefficients [K] (order SHAPE_KEY_NAMES), canonical vertices [N,3], joints [35,3]."""

    species: str
    breed: str
    coeffs: np.ndarray
    vertices: np.ndarray
    joints: np.ndarray


def _check_species(species: str) -> None:
    if species not in BREEDS:
        raise ValueError(f"unknown species {species!r}; choose one of {', '.join(SPECIES)}")


def preset(species: str, breed: str | None = None) -> np.ndarray:
    """Coefficient vector [K] of a breed (default: the species' first breed)."""
    _check_species(species)
    table = BREEDS[species]
    breed = breed or next(iter(table))
    if breed not in table:
        raise ValueError(f"unknown breed {breed!r} for {species}; choose one of {', '.join(table)}")
    c = np.zeros(len(SHAPE_KEY_NAMES))
    for k, v in table[breed].items():
        c[SHAPE_KEY_NAMES.index(k)] = v
    return c


def species_mean(species: str) -> np.ndarray:
    """Mean coefficients [K] over a species' breeds (the per-species baseline)."""
    _check_species(species)
    return np.mean([preset(species, b) for b in BREEDS[species]], axis=0)


def interpolate(a: np.ndarray, b: np.ndarray, w: float) -> np.ndarray:
    """(1 − w)·a + w·b: any mix of instances is again a valid instance (linear shape space)."""
    return (1.0 - w) * np.asarray(a, dtype=np.float64) + w * np.asarray(b, dtype=np.float64)


def mix(coeff_list, weights) -> np.ndarray:
    """Convex combination of several coefficient vectors (weights are normalised)."""
    w = np.asarray(weights, dtype=np.float64)
    w = w / w.sum()
    return np.tensordot(w, np.asarray(coeff_list, dtype=np.float64), axes=1)


def sample_coeffs(species: str, rng: np.random.Generator, breed: str | None = None,
                  noise: float = 0.18) -> tuple[str, np.ndarray]:
    """(breed, coefficients): a breed preset, mixed with up to 30 % of a sibling breed, plus Gaussian jitter."""
    _check_species(species)
    names = list(BREEDS[species])
    breed = breed or names[int(rng.integers(len(names)))]
    c = preset(species, breed)
    other = names[int(rng.integers(len(names)))]
    c = interpolate(c, preset(species, other), float(rng.uniform(0.0, 0.3)))
    jitter = rng.normal(0.0, noise, size=c.shape)
    jitter[-1] *= 0.3  # size varies less than proportions within a breed
    return breed, c + jitter


def sample(species: str, rng: np.random.Generator, breed: str | None = None, template=None) -> ShapeSample:
    """sample(species, rng) → shape coefficients → canonical vertices + joint positions."""
    if template is None:
        from animallift.canon.template import load_template
        template = load_template()
    breed, c = sample_coeffs(species, rng, breed)
    v, j = template.shape(c)
    return ShapeSample(species=species, breed=breed, coeffs=c.astype(np.float32), vertices=v, joints=j)
