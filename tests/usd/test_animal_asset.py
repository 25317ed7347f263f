"""The typed asset: built from predicted stage outputs, written by the one writer, read back unchanged."""
import numpy as np

from animallift.canon.template import load_template
from animallift.parts import Geometry, Texture
from animallift.usd.animal import AnimalAsset
from animallift.usd.read import read_asset


def test_from_prediction_round_trips_through_usd(tmp_path):
    t = load_template()
    v, joints = t.shape(np.zeros(len(t.shape_key_names)))
    tex = np.zeros((64, 64, 3), np.uint8)
    tex[..., 0] = 200
    asset = AnimalAsset.from_prediction(t, geometry=Geometry(v, joints), texture=Texture(tex), strands=None,
                                        custom_data={"species": "cat", "confidence": 0.5})
    written = asset.write(tmp_path / "animal.usda")
    back = read_asset(written.path)
    assert np.allclose(back.vertices, v, atol=1e-6) and np.allclose(back.joints, joints, atol=1e-6)
    assert np.array_equal(back.faces, t.faces) and back.joint_names == asset.joint_names
    assert back.species == "cat" and abs(float(back.custom_data["confidence"]) - 0.5) < 1e-9
    assert back.strands is None and np.allclose(back.texture[..., 0], 200 / 255, atol=1 / 255)
