"""The shape priors the geometry stage mixes: breed-table shape, species mix, confidence blend."""
import numpy as np

from animallift.canon.breeds import load_breeds
from animallift.canon.morphology import SPECIES, breed_coeffs
from animallift.canon.template import load_template
from animallift.recognize.recognition import Recognition
from animallift.recognize.shape_prior import breed_shape, confidence_blend, species_mix


def _rec(species_probs, breed_probs, mass=1.0, overridden=False):
    z = np.zeros(4, np.float32)
    return Recognition(np.asarray(species_probs, np.float32), np.asarray(breed_probs, np.float32),
                       np.zeros(5, np.int64), np.zeros(5, np.float32), mass, z.astype(np.int64), z,
                       np.zeros((4, 4), np.uint8), overridden, 0.25)


def test_breed_shape_is_the_tables_fitted_shape():
    t, table = load_template(), load_breeds()
    pug = next(i for i, b in enumerate(table) if b.id == "pug")
    probs = np.zeros(len(table), np.float32)
    probs[pug] = 1.0
    v = breed_shape(t, _rec(np.eye(6)[0], probs), k=5)
    assert np.allclose(v, t.shape(breed_coeffs(table[pug].id))[0], atol=1e-5)
    grey = next(i for i, b in enumerate(table) if b.id == "italian_greyhound")
    probs[grey] = 1.0  # half pug, half greyhound: a mix of the two, unlike either
    mixed = breed_shape(t, _rec(np.eye(6)[0], probs / 2), k=5)
    assert not np.allclose(mixed, v, atol=1e-3)


def test_species_mix_fuses_by_confidence_and_blend_follows_it():
    head = {s: (1.0 if s == "dog" else 0.0) for s in SPECIES}
    rec = _rec(np.eye(6)[SPECIES.index("cat")], np.ones(3) / 3, mass=0.5)  # confidence 0.5
    mix = species_mix(rec, head, "fused")
    assert abs(mix["cat"] - 0.5) < 1e-6 and abs(mix["dog"] - 0.5) < 1e-6
    assert species_mix(rec, head, "head") is None and species_mix(rec, head, "recognize")["cat"] == 1.0
    a, b = np.zeros((3, 3)), np.ones((3, 3))
    assert np.allclose(confidence_blend(rec, b, a), 0.5)
    sure = _rec(np.eye(6)[0], np.ones(3) / 3, overridden=True)  # set by the user: confidence 1, breed shape
    assert np.allclose(confidence_blend(sure, b, a), 1.0)


def test_coefficient_fit_recovers_shape_space_meshes_up_to_scale_and_shift():
    from animallift.recognize.shape_prior import CoefficientFit

    t = load_template()
    fit = CoefficientFit(t)
    rng = np.random.default_rng(3)
    for _ in range(3):
        c = rng.normal(0.0, 0.6, len(t.shape_key_names))
        c[-1] = rng.uniform(-0.4, 0.6)
        v, _ = t.shape(c)
        assert np.allclose(fit(v), c, atol=1e-4)
        # moved and rescaled: the same proportions, only the size key changes
        moved = fit(1.5 * v.astype(np.float64) + np.array([0.3, -2.0, 1.0]))
        assert np.allclose(moved[:-1], c[:-1], atol=1e-4)
        assert abs((1 + moved[-1]) - 1.5 * (1 + c[-1])) < 1e-4
