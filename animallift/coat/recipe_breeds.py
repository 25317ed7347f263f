"""Whose coat recipes are the texture's candidates: a species and its likeliest breed-table breeds.

The species is the argmax of the species distribution the geometry stage mixes its shapes by
(:func:`animallift.recognize.shape_prior.species_mix`, "fused"): c · p_recognizer + (1 − c) · p_head, c the
recognizer's confidence. A sure reading (real photos: c median 0.79 on the devset; 1 when the user sets the species)
keeps the recognizer's species; an unsure one (our renders, where the ImageNet classifier names the species of a
third) leans on the render-trained head. Breeds: the recognizer's likeliest ones when the species is its own; for
another species its ImageNet top-5 classes of that species' breeds (the classifier often sees a Siamese cat while
calling the animal a dog), and none when it saw none (then every breed of the species is a candidate).
"""
from __future__ import annotations

import numpy as np

from animallift.canon.breeds import load_breeds
from animallift.canon.morphology import SPECIES


def recipe_breeds(rec, head_species_probs: np.ndarray | None, k: int, fused: bool = True
                  ) -> tuple[str, tuple[str, ...]]:
    """(species, up to ``k`` breed-table ids, likeliest first; () = every breed of the species) for a
    :class:`animallift.recognize.recognition.Recognition` and the geometry head's species probabilities
    float [6] over canon.morphology.SPECIES (None: the recognizer alone)."""
    from animallift.recognize.shape_prior import species_mix

    species = rec.species
    if fused and head_species_probs is not None:
        head = {s: float(p) for s, p in zip(SPECIES, np.asarray(head_species_probs, np.float64).reshape(-1))}
        mix = species_mix(rec, head, "fused")
        species = max(SPECIES, key=lambda s: mix[s])  # first of equals in SPECIES order, as argmax
    table = load_breeds()
    if species == rec.species:
        return species, tuple(table[i].id for i in rec.likeliest_breeds(k))
    ids: list[str] = []
    for cls in np.asarray(rec.top5).reshape(-1):  # likeliest ImageNet class first
        ids += [b.id for b in table if b.species == species and int(cls) in b.imagenet and b.id not in ids]
    return species, tuple(ids[:k])
