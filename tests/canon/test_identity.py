import numpy as np
import pytest

from animallift.canon.identity import check_digest
from animallift.canon.template import TemplateConfig, build_template
from animallift.errors import TopologyMismatchError


def test_build_is_deterministic_and_matches_cache(template):
    a = build_template()
    for name in ("vertices", "faces", "uv", "uv_faces", "skin_weights", "skin_indices", "shape_dirs", "joints"):
        assert getattr(a, name).tobytes() == getattr(template, name).tobytes(), name
    assert a.digest == template.digest


def test_digest_mismatch_is_a_clear_error(template):
    check_digest(template.digest, template)
    coarse = build_template(TemplateConfig(levels=1))
    assert coarse.digest != template.digest
    with pytest.raises(TopologyMismatchError, match="made for canonical template"):
        check_digest(coarse.digest, template, what="checkpoint")
    with pytest.raises(TopologyMismatchError, match="<none recorded>"):
        check_digest(None, template)


def test_levels_are_configurable():
    coarse = build_template(TemplateConfig(levels=1))
    assert 1000 < coarse.num_vertices < 2000
    assert np.isfinite(coarse.skin_weights).all()
