"""Issue 14's anatomy keys: new shape keys only — the mean template (and so every dataset and the shipped weights)
stays byte-identical, and each key visibly changes its region."""
import hashlib
from dataclasses import fields, replace

import numpy as np
import pytest

from animallift.canon.cage import CageParams, build_cage
from animallift.canon.shape_space import SHAPE_KEY_NAMES

# recorded from the template before the anatomy keys were added (commit 1917ebe)
DIGEST = "cq1-defaa62a1b02af29faf7c485"
MEAN_SHA256 = {
    "vertices": "a24a5e836d807718d3abe08308c1a46a7d85095ee769d0e57d362792bad7f5fc",
    "uv": "bfec80748c7c422f2f9a5c161855bb35c692dc284fe5e882d774c57879ee0681",
    "face_part": "4a4f0ef23ffae678de4ca48339ed48865d150b7533b2a476e5c27487f5d20fd4",
    "skin_weights": "3f52b713ab4bffa28f1ca46a021adf8dc2991892ad82a79794b74b8033811431",
    "joints": "ec8fb49439f1de964e03d72337a5ca482a7a03ff0fbbe27c26d2f65f35f99131",
}
NEW_KEYS = ("skull_width", "skull_length", "forehead", "mane", "shoulder_mass", "haunch_mass", "waist", "leg_taper",
            "paw_size", "plantigrade")


def test_digest_and_mean_template_are_unchanged(template):
    assert template.digest == DIGEST
    for name, sha in MEAN_SHA256.items():
        got = hashlib.sha256(np.ascontiguousarray(getattr(template, name)).tobytes()).hexdigest()
        assert got == sha, f"{name} of the mean template changed"


def test_new_keys_exist_and_their_defaults_leave_the_cage():
    assert set(NEW_KEYS) <= set(SHAPE_KEY_NAMES) and SHAPE_KEY_NAMES[-1] == "size"
    mean = build_cage()
    names = {f.name for f in fields(CageParams)}
    assert set(NEW_KEYS) <= names
    assert np.array_equal(build_cage(CageParams()).vertices, mean.vertices)


@pytest.mark.parametrize("key", NEW_KEYS)
def test_each_new_key_moves_the_cage_and_keeps_topology(key):
    mean = build_cage()
    moved = build_cage(replace(CageParams(), **{key: getattr(CageParams(), key) + 0.8}))
    assert np.array_equal(moved.quads, mean.quads)
    assert np.abs(moved.vertices - mean.vertices).max() > 0.004, key


def test_species_anatomy_reads_in_the_shape(template):
    from animallift.canon.measure import measure
    from animallift.canon.morphology import preset

    def key(sp, k):
        return float(preset(sp)[SHAPE_KEY_NAMES.index(k)])
    assert key("bear", "plantigrade") > 0.5 and key("dog", "plantigrade") == 0.0
    assert key("lion", "mane") >= 1.0 and float(preset("lion", "lioness")[SHAPE_KEY_NAMES.index("mane")]) == 0.0
    # the cephalic index now follows the table (skull_width key): cat broad-headed, fox narrow
    cat, fox = (measure(template, *template.shape(preset(s))) for s in ("cat", "fox"))
    assert cat.skull_width > 0.8 and fox.skull_width < 0.55
