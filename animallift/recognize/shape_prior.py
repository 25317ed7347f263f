"""Where an asset's shape comes from, given what the recognizer read (the geometry stage's domain code).

- the breed-table prior: the template shaped by the recognizer's likeliest breeds (canon/breeds.yaml figures
  fitted to the shape keys, coefficients mixed by probability);
- the species mix that weighs the learned head's species mean shapes: the recognizer's, the head's own, or the
  two fused by the recognizer's confidence c (c·p_recognizer + (1 − c)·p_head);
- the confidence blend of the two shapes: c · breed shape + (1 − c) · species-means shape.
"""
from __future__ import annotations

import numpy as np

from animallift.canon.morphology import SPECIES, breed_coeffs as fitted_coeffs
from animallift.recognize.recognition import Recognition


def breed_coeffs(rec: Recognition, k: int) -> np.ndarray:
    """float64 [K]: the shape coefficients of ``rec``'s k most likely breeds, mixed by their probabilities."""
    from animallift.canon.breeds import load_breeds

    probs = np.asarray(rec.breed_probs, np.float64)
    top = rec.likeliest_breeds(k)
    table = load_breeds()
    return np.tensordot(probs[top] / probs[top].sum(), np.stack([fitted_coeffs(table[i].id) for i in top]), axes=1)


def breed_shape(template, rec: Recognition, k: int) -> np.ndarray:
    """float64 [N,3]: the template shaped by ``rec``'s k most likely breeds (coefficients mixed)."""
    return template.shape(breed_coeffs(rec, k))[0].astype(np.float64)


def coefficient_fit(template) -> "CoefficientFit":
    """The CoefficientFit of ``template``, built once per process (a pseudo-inverse of the shape basis, 0.1 s)."""
    if _FIT_CACHE.get("template") is not template:
        _FIT_CACHE.update(template=template, fit=CoefficientFit(template))
    return _FIT_CACHE["fit"]


_FIT_CACHE: dict = {}
_HEAD_CACHE: dict = {}


class CoefficientFit:
    """Shape coefficients of any mesh of the template's topology: least squares of
    V ≈ a·(V̄ + Σ β_k D_k) + t over (a, a·β, t), then β = (a·β)/a and size = a − 1. The metric is scale and
    translation free, and so is the fit; a mesh made by ``template.shape`` comes back exactly."""

    def __init__(self, template):
        mean = template.vertices.astype(np.float64).reshape(-1)
        dirs = template.shape_dirs.astype(np.float64).reshape(template.shape_dirs.shape[0], -1)
        n = template.vertices.shape[0]
        trans = np.zeros((3, n * 3))
        for axis in range(3):
            trans[axis, axis::3] = 1.0
        self._basis_pinv = np.linalg.pinv(np.concatenate([mean[None], dirs, trans]).T)
        self._keys = dirs.shape[0]

    def __call__(self, vertices: np.ndarray) -> np.ndarray:
        """[N,3] -> float64 [K] (the template's shape_key_names order, size last)."""
        x = self._basis_pinv @ np.asarray(vertices, np.float64).reshape(-1)
        a = float(x[0])
        return np.concatenate([x[1:1 + self._keys] / a, [a - 1.0]])


def species_mix(rec: Recognition, head: dict[str, float] | None, source: str) -> dict[str, float] | None:
    """{species: probability} that mixes the species mean shapes: ``source`` "recognize", "head" (None: the
    head's own classifier decides) or "fused" (the recognizer's when the model has no classifier)."""
    given = {s: float(v) for s, v in zip(SPECIES, rec.species_probs)}
    if source == "head":
        return None
    if source == "fused" and head is not None:
        c = rec.confidence
        return {s: c * given[s] + (1.0 - c) * head.get(s, 0.0) for s in SPECIES}
    return given


def confidence_blend(rec: Recognition, breed: np.ndarray, species: np.ndarray) -> np.ndarray:
    """c · breed + (1 − c) · species, c the recognizer's confidence: a sure reading of a photo takes the breed's
    measured shape, an unsure one (our renders) the shape the head learned on renders."""
    c = rec.confidence
    return c * breed + (1.0 - c) * species


PRIOR_INPUTS = ("pooled", "head_probs", "head_coeffs", "rec_probs", "confidence", "animal_mass", "breed_coeffs")
"""What the prior-first head (model/prior_geometry.py) reads, in this order."""


def prior_inputs(model, fit: CoefficientFit, enc, rec: Recognition, k: int) -> dict[str, np.ndarray]:
    """The prior-first head's inputs for one photo, float32 rows [1, ·]: the v1 geometry head's pooled feature,
    its species probabilities and the coefficients of its own shape (CoefficientFit), the recognizer's species
    probabilities, confidence and animal mass, and the breed-table coefficients of its k likeliest breeds.
    One owner: the geometry stage and the head's training features (train/prior_geometry.py) both call it."""
    import torch

    with torch.inference_mode():
        pooled = model.geometry.pooled(enc.tokens)[0].numpy()
        head = model.predict_species(enc)
        head_probs = [float(head[s][0]) if head and s in head else 0.0 for s in SPECIES]
        own = model.predict_geometry(enc, None)[0].numpy()
    row = {"pooled": pooled, "head_probs": head_probs, "head_coeffs": fit(own),
           "rec_probs": rec.species_probs, "confidence": [rec.confidence], "animal_mass": [rec.animal_mass],
           "breed_coeffs": breed_coeffs(rec, k)}
    return {name: np.asarray(row[name], np.float32).reshape(1, -1) for name in PRIOR_INPUTS}


def learned_shape(model, template, enc, rec: Recognition, k: int, head_folder: str
                  ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(vertices float32 [N,3], gate float32 [1], head species probabilities float32 [6]) of the prior-first
    head saved in ``head_folder`` (``pipeline train-prior`` RUN/final; loaded once per process per content)."""
    import torch

    from animallift.engine.keys import tree_digest
    from animallift.errors import InputError
    from animallift.model.prior_geometry import load_prior_head

    if not head_folder:
        raise InputError("geometry.shape_prior learned needs geometry.prior_head (a `pipeline train-prior` "
                         "RUN/final folder); set it in pipeline.yaml or choose another shape_prior")
    key = tree_digest(head_folder)
    if _HEAD_CACHE.get("key") != key:
        _HEAD_CACHE.update(key=key, head=load_prior_head(head_folder, keys=len(template.shape_key_names)))
    x = prior_inputs(model, coefficient_fit(template), enc, rec, k)
    with torch.inference_mode():
        coeffs, gate = _HEAD_CACHE["head"]({name: torch.from_numpy(v) for name, v in x.items()})
    v = template.shape(coeffs[0].numpy().astype(np.float64))[0]
    return v, gate[0].numpy().astype(np.float32), x["head_probs"][0]
