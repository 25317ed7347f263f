"""Datagen with the breed table: the breed-level split over table ids, continuous-breed labels staying in
their split, and the table-driven coat / groom choice."""
import numpy as np

from animallift.canon import morphology as M
from animallift.synth import datagen_io as io
from animallift.synth.datagen import breeds_by_species, sample_identity, sample_seed, sample_streams


def _split():
    return io.split_of(io.breed_splits(breeds_by_species(M.BREEDS)))


def test_table_split_holds_out_breeds_of_every_species():
    split = _split()
    table = breeds_by_species(M.BREEDS)
    assert set(split) == {b for bs in table.values() for b in bs} and "labrador" not in split  # ids, no aliases
    for species, names in table.items():
        got = {split[b] for b in names}
        assert {"train", "test"} <= got, species  # every species has a held-out test breed
    assert sum(v == "test" for v in split.values()) >= 6 and sum(v == "train" for v in split.values()) > 100


def test_datagen_labels_stay_in_the_drawn_breeds_split(template):
    split = _split()
    table = breeds_by_species(M.BREEDS)
    for i in range(8):
        seed = sample_seed(11, i)
        species, drawn = sample_identity(seed, table)
        s = M.sample_continuous(species, sample_streams(seed)["shape"], breed=drawn, splits=split, template=template)
        assert split[s.breed] == split[drawn] == split[s.mix["a"]] == split[s.mix["b"]]
        again = M.sample_continuous(species, sample_streams(seed)["shape"], breed=drawn, splits=split, template=template)
        assert np.array_equal(s.vertices, again.vertices) and s.attributes == again.attributes


def test_table_breeds_get_coats_and_grooms_from_their_coat_entry(template):
    from animallift.synth.groom_presets import preset_for
    from animallift.synth.texture import coat_texture

    rng = np.random.default_rng(0)
    assert preset_for("dog", "standard_poodle", rng).name == "curly"
    assert preset_for("dog", "airedale", rng).name == "wire"
    assert preset_for("dog", "mexican_hairless", rng).name == "hairless"
    assert preset_for("dog", "labrador_retriever", rng).name == preset_for("dog", "labrador", rng).name
    img, info = coat_texture(template, "dog", "dalmatian", np.random.default_rng(1), 64, detail=False)
    assert info["pattern"] == "dalmatian_spotted" and img.shape == (64, 64, 3)
    mask = template.uv_mask(64)
    assert img[mask].mean() > 0.5  # mostly white with spots
    _, info = coat_texture(template, "fox", "red_fox", np.random.default_rng(2), 64, detail=False)
    assert info["pattern"].startswith("red_fox_")  # hand-written recipes still win


import pytest  # noqa: E402


@pytest.fixture(scope="module")
def template():
    from animallift.canon.template import load_template
    return load_template()
