"""Which ImageNet-1k classes count for which of our six species, and how much.

The frozen ImageNet classifier (EfficientNet-Lite0, trained on real photos) knows 130 classes of our species:
118 dog breeds (151–268), 4 wolves (269–272: timber, white/arctic, red wolf, coyote), 4 foxes (277–280: red,
kit, Arctic, grey), 5 domestic cats (281–285: tabby, tiger cat, Persian, Siamese, Egyptian), the lion (291) and
4 bears (294–297: brown, American black, ice/polar, sloth). Their probabilities count fully (weight 1).

Near-misses are animals the classifier confuses with ours, or that a user may photograph expecting the nearest
asset; their probability counts with weight 0.5 towards the species whose template fits them best, so they lift
the right species without making a confident claim:
- dingo (273) → dog (a dog that lives wild); dhole (274), African hunting dog (275) → wolf (wild pack canids);
  hyena (276) → wolf (a long-legged, dog-shaped carnivore);
- cougar (286) → lion (a big uniformly tan cat; our lion without mane is the closest template);
  lynx (287) → cat (a short-tailed cat, the size of a large dog);
- leopard (288), snow leopard (289), jaguar (290), tiger (292), cheetah (293) → lion (big cats);
- giant panda (388) → bear; lesser (red) panda (387) → fox (a red, bushy-tailed small carnivore).
Everything else (other animals, objects, scenes) counts for nothing: the sum of the weighted probabilities is the
photo's *animal mass*. A low mass (a landscape, a horse, a blank image) still gives the nearest species, with a
warning (see :mod:`animallift.recognize.recognition`).
"""
from __future__ import annotations

import numpy as np

from animallift.canon.morphology import SPECIES

_FULL: dict[str, tuple[int, ...]] = {
    "dog": tuple(range(151, 269)),
    "wolf": (269, 270, 271, 272),
    "fox": (277, 278, 279, 280),
    "cat": (281, 282, 283, 284, 285),
    "lion": (291,),
    "bear": (294, 295, 296, 297),
}
NEAR_MISS_WEIGHT = 0.5
_NEAR: dict[int, str] = {273: "dog", 274: "wolf", 275: "wolf", 276: "wolf", 286: "lion", 287: "cat", 288: "lion",
                         289: "lion", 290: "lion", 292: "lion", 293: "lion", 388: "bear", 387: "fox"}


def species_weights() -> np.ndarray:
    """float32 [1000, 6]: how much each ImageNet class's probability counts for each species (SPECIES order)."""
    w = np.zeros((1000, len(SPECIES)), np.float32)
    for species, classes in _FULL.items():
        w[list(classes), SPECIES.index(species)] = 1.0
    for cls, species in _NEAR.items():
        w[cls, SPECIES.index(species)] = NEAR_MISS_WEIGHT
    return w


def species_classes(species: str) -> tuple[int, ...]:
    """The ImageNet classes that count fully for ``species``."""
    return _FULL[species]


def species_scores(probs: np.ndarray) -> tuple[np.ndarray, float]:
    """ImageNet probabilities [1000] -> (species probabilities float32 [6] summing to 1, animal mass in [0,1]).

    The species probabilities are the weighted class sums renormalised; with no mass at all they are uniform.
    """
    scores = np.asarray(probs, np.float64) @ species_weights().astype(np.float64)
    mass = float(scores.sum())
    if mass <= 1e-12:
        return np.full(len(SPECIES), 1.0 / len(SPECIES), np.float32), 0.0
    return (scores / mass).astype(np.float32), min(mass, 1.0)
