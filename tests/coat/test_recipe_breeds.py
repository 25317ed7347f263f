"""Which species and breeds the texture's recipe candidates come from, and the shading compensation of the
photo's colours."""
import numpy as np
import pytest

from animallift.canon.breeds import load_breeds
from animallift.canon.morphology import SPECIES
from animallift.coat.curves import QUANTILES
from animallift.coat.photo_coat import lit_curves
from animallift.coat.recipe_breeds import recipe_breeds
from animallift.recognize.recognition import Recognition

TABLE = load_breeds()


def _onehot(species: str, p: float) -> np.ndarray:
    out = np.full(6, (1.0 - p) / 5, np.float32)
    out[SPECIES.index(species)] = p
    return out


def _rec(species: str, p: float, mass: float, breeds: dict[str, float], top5: list[int]) -> Recognition:
    bp = np.zeros(len(TABLE), np.float32)
    for b, v in breeds.items():
        bp[[t.id for t in TABLE].index(b)] = v
    return Recognition(_onehot(species, p), bp, np.array(top5, np.int64), np.full(5, 0.1, np.float32), mass,
                       np.array([0, 0, 10, 10]), np.array([0, 0, 10, 10], np.float32), np.ones((10, 10), np.uint8),
                       False, 0.25)


def _cls(breed: str) -> int:
    return next(t for t in TABLE if t.id == breed).imagenet[0]


def test_sure_reading_keeps_the_recognizers_species_and_likeliest_breeds():
    rec = _rec("dog", 0.95, 0.95, {"pug": 0.6, "beagle": 0.3, "basset": 0.1}, [_cls("pug")] * 5)
    assert recipe_breeds(rec, _onehot("cat", 0.9), 2) == ("dog", ("pug", "beagle"))


def test_unsure_reading_takes_the_heads_species_and_its_breeds_among_the_imagenet_top5():
    rec = _rec("dog", 0.4, 0.3, {"pug": 1.0}, [_cls("pug"), _cls("siamese_cat"), _cls("tabby"), 1, 2])
    assert recipe_breeds(rec, _onehot("cat", 0.9), 1) == ("cat", ("siamese_cat",))
    assert recipe_breeds(rec, _onehot("cat", 0.9), 5) == ("cat", ("siamese_cat", "tabby"))


def test_head_species_without_top5_breeds_leaves_every_breed_a_candidate():
    rec = _rec("dog", 0.4, 0.3, {"pug": 1.0}, [_cls("pug"), 1, 2, 3, 4])
    assert recipe_breeds(rec, _onehot("lion", 0.9), 1) == ("lion", ())


@pytest.mark.parametrize("head, fused", [(None, True), ("cat", False)])
def test_recognizer_alone_without_head_or_fusion(head, fused):
    rec = _rec("dog", 0.4, 0.3, {"pug": 1.0}, [_cls("siamese_cat")] * 5)
    probs = None if head is None else _onehot(head, 0.9)
    assert recipe_breeds(rec, probs, 1, fused=fused) == ("dog", ("pug",))


def test_lit_curves_lift_lightness_and_scale_chroma_with_it():
    curves = np.stack([np.linspace(20, 80, len(QUANTILES)), np.full(len(QUANTILES), 20.0),
                       np.full(len(QUANTILES), 30.0)], axis=1)
    assert np.allclose(lit_curves(curves, 0.5), curves)
    lit = lit_curves(curves, 0.7)
    assert np.all(lit[:, 0] >= curves[:, 0] - 1e-9) and np.all(np.diff(lit[:, 0]) >= 0)
    assert np.interp(0.5, QUANTILES, lit[:, 0]) == pytest.approx(np.interp(0.7, QUANTILES, curves[:, 0]), abs=0.5)
    gain = (lit[:, 0] + 16) / (curves[:, 0] + 16)
    assert np.allclose(lit[:, 1], 20.0 * gain) and np.allclose(lit[:, 2], 30.0 * gain)
    assert np.allclose(lit[:, 2] / lit[:, 1], 1.5)  # hue kept
