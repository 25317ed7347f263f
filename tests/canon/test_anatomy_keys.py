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
    # re-recorded in session 7: the joints are now exact sums (template._exact_regress) instead of a BLAS matmul,
    # whose last bit differed between CPUs (ec8fb494… before, d964a670… on an AMD EPYC)
    "joints": "5b5de89064f75cd49401f5822a1157d8b5c5e411fc5cf612d0f8cf12c4bc1e7e",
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


# issue 14, fourth pass: head keys (also zero at the mean)
HEAD_KEYS = ("stop", "muzzle_taper", "ear_width")


def _ring_profile(cage, r):
    """(top z, bottom z, half-width) of body ring r of a cage (vertex 6 dorsal, 0 ventral, 3 left)."""
    ring = cage.vertices[cage.landmarks["body_rings"][r]]
    return ring[6, 2], ring[0, 2], ring[3, 1] - ring[:, 1].mean()


def test_head_keys_default_to_the_mean_and_shape_the_head():
    assert set(HEAD_KEYS) <= set(SHAPE_KEY_NAMES) and SHAPE_KEY_NAMES[-1] == "size"
    mean = build_cage()
    for key in HEAD_KEYS:
        moved = build_cage(replace(CageParams(), **{key: 1.0}))
        assert np.array_equal(moved.quads, mean.quads)
        assert np.abs(moved.vertices - mean.vertices).max() > 0.004, key
    # stop: the brow (ring 13) rises while the muzzle's top line (rings 14-16) drops
    stop = build_cage(replace(CageParams(), stop=1.0))
    assert _ring_profile(stop, 13)[0] > _ring_profile(mean, 13)[0] + 0.003
    assert all(_ring_profile(stop, r)[0] < _ring_profile(mean, r)[0] - 0.008 for r in (14, 15, 16))
    # muzzle_taper: the nose ring gets narrower and shallower, the ring behind the stop keeps its size
    taper = build_cage(replace(CageParams(), muzzle_taper=1.0))
    (t0, b0, w0), (t1, b1, w1) = _ring_profile(mean, 16), _ring_profile(taper, 16)
    assert w1 < 0.8 * w0 and (t1 - b1) < 0.8 * (t0 - b0)
    assert np.allclose(_ring_profile(taper, 13), _ring_profile(mean, 13), atol=1e-3)  # only its frame tilts
    # ear_width: broader ears of the same length
    ear = build_cage(replace(CageParams(), ear_width=1.0))
    e0, e1 = (c.vertices[c.landmarks["ear_l"]] for c in (mean, ear))
    assert np.ptp(e1[-1], axis=0).max() > 1.3 * np.ptp(e0[-1], axis=0).max()
    assert abs(e1[-1].mean(axis=0)[2] - e0[-1].mean(axis=0)[2]) < 1e-9


def test_bears_and_cats_use_the_head_keys():
    from animallift.canon.morphology import preset

    def key(sp, k):
        return float(preset(sp)[SHAPE_KEY_NAMES.index(k)])
    assert key("bear", "muzzle_taper") > 1.0 and key("bear", "ear_width") > 1.0 and key("cat", "stop") > 1.0
    assert all(key(sp, k) == 0.0 for sp in ("dog", "fox", "wolf", "lion") for k in HEAD_KEYS)
