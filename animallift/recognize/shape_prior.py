"""Where an asset's shape comes from, given what the recognizer read (the geometry stage's domain code).

- the breed-table prior: the template shaped by the recognizer's likeliest breeds (canon/breeds.yaml figures
  fitted to the shape keys, coefficients mixed by probability);
- the species mix that weighs the learned head's species mean shapes: the recognizer's, the head's own, or the
  two fused by the recognizer's confidence c (c·p_recognizer + (1 − c)·p_head);
- the confidence blend of the two shapes: c · breed shape + (1 − c) · species-means shape.
"""
from __future__ import annotations

import numpy as np

from animallift.canon.morphology import SPECIES
from animallift.recognize.recognition import Recognition


def breed_shape(template, rec: Recognition, k: int) -> np.ndarray:
    """float64 [N,3]: the template shaped by ``rec``'s k most likely breeds (coefficients mixed)."""
    from animallift.canon.breeds import load_breeds

    probs = np.asarray(rec.breed_probs, np.float64)
    top = np.argsort(-probs, kind="stable")[:k]
    top = top[probs[top] > 0]
    table = load_breeds()
    coeffs = np.tensordot(probs[top] / probs[top].sum(), np.stack([table[i].coeffs() for i in top]), axes=1)
    return template.shape(coeffs)[0].astype(np.float64)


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
