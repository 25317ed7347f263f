"""The texture stage's params class is the domain config (animallift.coat.photo_coat.PhotoCoatConfig): every
``--set texture.NAME`` a user had before it reaches photo_coat, under its old name and range (issue 26)."""
from __future__ import annotations

import dataclasses

import pytest

from animallift.coat.photo_coat import PhotoCoatConfig
from animallift.engine.spec import load_spec
from animallift.engine.errors import SpecError
from animallift.stages.texture import DECLARATION

USER_NAMES = ("res", "breeds", "species_from", "candidates_per_breed", "chroma_keep", "lit_median", "seed",
              "illuminant", "illuminant_region", "illuminant_strength", "coat_hues")


def test_the_params_class_is_the_domain_config_with_every_old_name():
    assert DECLARATION.params is PhotoCoatConfig
    assert set(USER_NAMES) <= {f.name for f in dataclasses.fields(PhotoCoatConfig)}


def test_set_values_reach_the_config_and_its_light():
    p = load_spec(overrides=["texture.coat_hues=false", "texture.illuminant=grey_edge",
                             "texture.illuminant_region=background", "texture.illuminant_strength=0.25",
                             "texture.breed_prior=0.1"]).stages["texture"].params
    assert isinstance(p, PhotoCoatConfig) and p.coat_hues is False and p.breed_prior == 0.1
    assert (p.light.method, p.light.region, p.light.strength) == ("grey_edge", "background", 0.25)
    assert PhotoCoatConfig().light == type(p.light)()  # the defaults are the illuminant module's


@pytest.mark.parametrize("override, message", [
    ("texture.res=8", r"texture\.res: must be >= 16"),
    ("texture.illuminant=sunlight", r"texture\.illuminant"),
    ("texture.breed_prior=2", r"texture\.breed_prior: must be >= 0.0 and <= 1.0, got 2.0"),
])
def test_out_of_range_values_are_one_line_spec_errors(override, message):
    with pytest.raises(SpecError, match=message):
        load_spec(overrides=[override])
