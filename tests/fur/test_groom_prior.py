"""The breed groom prior: expected strand lengths per cell, and the head's strands pulled towards them."""
import numpy as np
import pytest

from animallift.fur.groom_prior import apply_length_prior, breed_length_map, strand_lengths


@pytest.fixture(scope="module")
def template():
    from animallift.canon.template import load_template

    return load_template()


def test_length_prior_keeps_shape_and_takes_the_mixed_length():
    rng = np.random.default_rng(0)
    off = np.cumsum(rng.normal(0, 0.002, (4, 4, 5, 3)), axis=2).astype(np.float32)
    off[0, 0] = 0.0  # no fur in this cell: stays
    prior = np.full((4, 4), 0.03, np.float32)
    prior[1, 1] = 0.0  # the prior grows none here: the head's strand stays
    assert np.array_equal(apply_length_prior(off, prior, 0.0), off)
    half = apply_length_prior(off, prior, 0.5)
    own = strand_lengths(off)
    got = strand_lengths(half)
    use = (own > 0) & (prior > 0)
    assert np.allclose(got[use], 0.5 * 0.03 + 0.5 * own[use], rtol=1e-4)
    assert np.array_equal(half[1, 1], off[1, 1]) and np.array_equal(half[0, 0], off[0, 0])
    # the same direction at every point: a rescale about the root
    a, b = off[2, 3].ravel(), half[2, 3].ravel()
    assert abs(a @ b / np.linalg.norm(a) / np.linalg.norm(b) - 1) < 1e-5


def test_a_lion_prior_grows_a_mane_and_a_pug_a_short_coat(template):
    v, _ = template.shape(np.zeros(len(template.shape_key_names)))
    lion = breed_length_map(template, v, [("lion", "lion", 1.0)], 64)
    pug = breed_length_map(template, v, [("dog", "pug", 1.0)], 64)
    valid = template.uv_cell_lookup(64)[2]
    assert (lion[~valid] == 0).all() and lion.dtype == np.float32
    fur = (lion > 0) & (pug > 0)
    assert np.quantile(lion[fur], 0.95) > 3 * np.quantile(pug[fur], 0.95)  # the mane
    assert np.median(pug[fur]) < 0.01
    mixed = breed_length_map(template, v, [("lion", "lion", 1.0), ("dog", "pug", 3.0)], 64)
    assert np.allclose(mixed[fur], 0.25 * lion[fur] + 0.75 * pug[fur], rtol=1e-5)


def test_fur_stage_follows_a_sure_reading_and_not_with_groom_prior_zero(tmp_path):
    from animallift.evaluate.pipeline_predictor import PipelinePredictor

    img = "examples/chelsea_cat.png"

    def fur(*sets):
        return PipelinePredictor(overrides=sets, outputs=("fur",)).run_stages(img)["fur"].offsets

    head = fur("recognize.species=lion", "fur.groom_prior=0")
    lion = fur("recognize.species=lion")  # set by the user: confidence 1, the lion's groom
    assert np.quantile(strand_lengths(lion), 0.99) > 2 * np.quantile(strand_lengths(head), 0.99)


@pytest.mark.slow
def test_fur_stage_density_follows_the_bodys_skin_area(template):
    """Issue 22: the child strands per guide come from the breeds' coat on this body, so a bear built from the
    same photo carries its coat as densely per cm² as a cat does (the head alone did not: 3/cm² on a lion)."""
    from animallift.evaluate.pipeline_predictor import PipelinePredictor
    from animallift.fur.density import measure

    img = "examples/chelsea_cat.png"
    per = {}
    for sp in ("cat", "bear"):
        out = PipelinePredictor(overrides=(f"recognize.species={sp}",), outputs=("fur", "geometry")).run_stages(img)
        v = out["geometry"].vertices
        dens = out["fur"].density
        valid = template.uv_cell_lookup(dens.shape[0])[2]
        per[sp] = measure(v, template.faces, int(valid.sum()), int(np.rint(np.maximum(dens, 0)).sum()))
    assert per["bear"].skin_cm2 > 4 * per["cat"].skin_cm2
    assert per["bear"].rendered_per_cm2 >= per["cat"].rendered_per_cm2 > 25
