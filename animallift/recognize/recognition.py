"""What the animal in a photo is and where it is: the typed result of the ``recognize`` stage.

:func:`recognize` finds the animal (the user's box, else an informative alpha channel, else the animal mask of
:mod:`animallift.photo.mask`), classifies it with the frozen ImageNet classifier
(:mod:`animallift.recognize.classifier`) and reads the probabilities as species
(:mod:`animallift.recognize.species_map`) and as breeds of the breed table (:mod:`animallift.canon.breeds`).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from animallift.canon.morphology import SPECIES
from animallift.fields import array, param
from animallift.preprocess import square_box  # noqa: F401 - re-exported (the crop every model stage sees)

LOW_MASS_WARNING = ("no dog, cat, fox, wolf, bear or lion recognised in the photo (animal mass {mass:.2f}); "
                    "the asset is the closest species ({species}); set recognize.species=NAME to choose one")
MARGIN_WARNING = ("the species is uncertain: {first} {p1:.2f} against {second} {p2:.2f}; set recognize.species=NAME "
                  "if it is the {second}")
MIN_SPECIES_MARGIN = 0.55
"""top-1 minus top-2 species probability below which the run warns. Devset (docs/photo_api.md): the spectacled
bear read as a dog 0.72 / bear 0.25 (margin 0.47) and the lying lion 0.73 / dog 0.26 (0.47) are flagged, the
greyscale wolf (0.54) and the 17 others (>= 0.81) are not; the far black cat is a sure dog (0.94), which only its
small mask can flag (:mod:`animallift.photo.mask_doubts`)."""


@dataclass(frozen=True)
class RecognizeConfig:
    """How the photo is read: the recognize stage's params (``--set recognize.NAME=value``)."""
    species: Literal["", "dog", "cat", "fox", "wolf", "bear", "lion"] = param(
        "", "species of the asset; \"\": recognised from the photo")
    bbox: tuple[float, float, float, float] | str | None = param(
        None, "animal box: [x0,y0,x1,y1] in pixels of the upright photo, or frac:x0,y0,x1,y1 in fractions of "
              "the frame (0..1); each side >= 32 px; null: the alpha mask, else found")
    margin: float = param(0.08, "border around the animal box, as a fraction of its longer side", ge=0.0, le=4.0)
    flip: bool = param(True, "also classify the mirrored views")
    whole_frame: bool = param(True, "also classify the whole frame, not only the animal crop")
    mask: Literal["salient", "grabcut"] = param(
        "salient", "animal mask: salient-object net blobs the classifier points at, or CAM-seeded GrabCut")
    min_animal_mass: float = param(0.25, "below this share of dog/cat/fox/wolf/bear/lion classes the run warns "
                                         "that no such animal was recognised", ge=0.0, le=1.0)

    def __post_init__(self):
        if isinstance(self.bbox, str):  # the fractions' syntax is checked with the pipeline file, before any photo
            from animallift.errors import InputError
            from animallift.preprocess import parse_fraction_bbox

            try:
                parse_fraction_bbox(self.bbox)
            except InputError as exc:  # the params check turns a ValueError into the SpecError naming the param
                raise ValueError(str(exc)) from None


@dataclass(frozen=True)
class Recognition:
    """The recognize stage's artifact.

    species_probs over canon.morphology.SPECIES (sums to 1); breed_probs over canon.breeds.load_breeds() order
    (sums to 1 within the recognised species); top5 ImageNet class ids with top5_probs; animal_mass: weighted
    probability of our species' classes in [0,1]; crop_box square x0, y0, x1, y1 in photo pixels (may extend
    past the photo; margin included) — the square every model stage sees; animal_box the tight animal box; mask
    animal mask of the photo (255 = animal); overridden: the species came from the user.
    """
    species_probs: np.ndarray = array("float32", 6)
    breed_probs: np.ndarray = array("float32", "B")
    top5: np.ndarray = array("int64", 5)
    top5_probs: np.ndarray = array("float32", 5)
    animal_mass: float = array("float32")
    crop_box: np.ndarray = array("int64", 4)
    animal_box: np.ndarray = array("float32", 4)
    mask: np.ndarray = array("uint8", "H", "W", doc="255 = animal, photo pixels")
    overridden: bool = array("bool")
    min_animal_mass: float = array("float32")

    @property
    def species(self) -> str:
        return SPECIES[int(np.argmax(self.species_probs))]

    @property
    def confidence(self) -> float:
        """How sure the recognizer is of the species: its probability times the animal mass (1.0 when set by
        the user)."""
        return 1.0 if self.overridden else float(self.species_probs.max()) * self.animal_mass

    @property
    def warnings(self) -> list[str]:
        """What the user should know about this reading, one sentence each (empty: nothing). The recognize
        stage owns these; later stages add theirs to the summary with :func:`add_warnings`."""
        from animallift.photo.mask_doubts import mask_doubts

        out = []
        if not self.overridden:
            if self.animal_mass < self.min_animal_mass:
                out.append(LOW_MASS_WARNING.format(mass=self.animal_mass, species=self.species))
            order = np.argsort(-np.asarray(self.species_probs), kind="stable")
            p1, p2 = (float(self.species_probs[i]) for i in order[:2])
            if p1 - p2 < MIN_SPECIES_MARGIN:
                out.append(MARGIN_WARNING.format(first=SPECIES[order[0]], p1=p1, second=SPECIES[order[1]], p2=p2))
        if self.mask.size:
            out += mask_doubts(self.mask)
        return out

    @property
    def warning(self) -> str | None:
        """:attr:`warnings` in one line ("; "-joined), None when there are none."""
        return "; ".join(self.warnings) or None

    def likeliest_breeds(self, k: int | None = None) -> np.ndarray:
        """int64 indices into canon.breeds.load_breeds() of the k most likely breeds with a probability above
        0 (all of them when k is None), most likely first (ties in table order)."""
        order = np.argsort(-np.asarray(self.breed_probs), kind="stable")[:k]
        return order[np.asarray(self.breed_probs)[order] > 0]

    def top_breeds(self, k: int = 3) -> list[tuple[str, float]]:
        """The k most likely breed-table entries (id, probability rounded for reports), most likely first."""
        from animallift.canon.breeds import load_breeds

        table = load_breeds()
        return [(table[i].id, round(float(self.breed_probs[i]), 4)) for i in self.likeliest_breeds(k)]

    def summary(self) -> dict:
        """What reaches the user (asset.json, SkelRoot customData)."""
        out = {"species": self.species,
               "species_probabilities": {s: round(float(p), 4) for s, p in zip(SPECIES, self.species_probs)},
               "breeds": [{"breed": b, "probability": p} for b, p in self.top_breeds(3)],
               "confidence": round(self.confidence, 4), "animal_mass": round(self.animal_mass, 4),
               "species_source": "user" if self.overridden else "recognised"}
        return add_warnings(out, self.warnings)


def add_warnings(summary: dict, more) -> dict:
    """``summary`` (a :meth:`Recognition.summary`, or asset.json) with the sentences ``more`` appended to its
    ``warnings`` list and ``warning`` (the same, "; "-joined: the run output and the SkelRoot customData, which
    holds no lists) updated; neither key when there are none. For any stage that doubts its result (e.g. a fit
    to the photo whose IoU is low)."""
    warnings = list(summary.get("warnings", [])) + [str(w) for w in more if w]
    out = {k: v for k, v in summary.items() if k not in ("warnings", "warning")}
    return {**out, "warnings": warnings, "warning": "; ".join(warnings)} if warnings else out


def breed_probabilities(probs: np.ndarray, species: str) -> np.ndarray:
    """float32 [B] over the breed table: the ImageNet probability of each entry's classes, renormalised within
    ``species``; an entry without an ImageNet class gets nothing, unless no entry of the species has any mass,
    then the species' entries share it evenly."""
    from animallift.canon.breeds import load_breeds

    table = load_breeds()
    out = np.zeros(len(table), np.float64)
    members = [i for i, b in enumerate(table) if b.species == species]
    for i in members:
        out[i] = sum(float(probs[c]) for c in table[i].imagenet)
    if out.sum() <= 1e-12:
        out[members] = 1.0
    return (out / out.sum()).astype(np.float32)


def recognize(image, config: RecognizeConfig = RecognizeConfig()) -> Recognition:
    """Read a LoadedImage (animallift.imaging): where the animal is, what species and breed it is."""
    from animallift.errors import InputError
    from animallift.recognize.classifier import imagenet_probabilities
    from animallift.recognize.species_map import species_scores

    if config.species and config.species not in SPECIES:
        raise InputError(f"recognize.species {config.species!r} is not one of {', '.join(SPECIES)}; "
                         f"set e.g. --set recognize.species=cat, or \"\" to recognise it")
    rgb = image.rgb
    box, mask = _locate(image, config)
    crop = square_box(box, config.margin)
    probs = imagenet_probabilities(rgb, tuple(int(v) for v in crop), config.flip, config.whole_frame)
    species_probs, mass = species_scores(probs)
    overridden = bool(config.species)
    if overridden:
        species_probs = np.eye(len(SPECIES), dtype=np.float32)[SPECIES.index(config.species)]
    species = SPECIES[int(np.argmax(species_probs))]
    top = np.argsort(-probs, kind="stable")[:5]
    return Recognition(np.asarray(species_probs, np.float32),
                       np.asarray(breed_probabilities(probs, species), np.float32), top.astype(np.int64),
                       probs[top].astype(np.float32), float(mass), np.asarray(crop, np.int64),
                       np.asarray(box, np.float32), np.asarray(mask, np.uint8), overridden, config.min_animal_mass)


def _locate(image, config: RecognizeConfig):
    """(tight box x0, y0, x1, y1 in pixels, uint8 mask [H,W]): the user's bbox (with the found mask, for the
    coat colours), else the photo's alpha when informative, else the estimated animal mask."""
    from animallift.photo.mask import MaskConfig, animal_mask, refine_mask
    from animallift.preprocess import check_bbox

    h, w = image.rgb.shape[:2]
    if config.bbox is not None:
        x0, y0, x1, y1 = check_bbox(config.bbox, w, h)
        seed = np.zeros((h, w), np.float32)  # GrabCut seeded by the user's box; nothing outside it is animal
        seed[int(y0):int(np.ceil(y1)), int(x0):int(np.ceil(x1))] = 1.0
        soft, _ = refine_mask(image.rgb, seed)
        soft = soft * seed
        return (x0, y0, x1, y1), np.rint(np.clip(soft, 0, 1) * 255).astype(np.uint8)
    found = animal_mask(image.rgb, alpha=image.mask, config=MaskConfig(method=config.mask))
    return found.box, np.rint(np.clip(found.mask, 0, 1) * 255).astype(np.uint8)
