"""model/lite0.py rebuilds timm's efficientnet_lite0 without importing timm: same keys, shapes, order, outputs."""
import pytest
import torch

from animallift.model.lite0 import EfficientNetLite0


def test_lite0_has_the_package_tensor_count_and_runs():
    torch.set_num_threads(1)
    m = EfficientNetLite0().eval()
    assert len(m.state_dict()) == 296          # the package .pth has 296 tensors, loaded by position
    with torch.inference_mode():
        f = m.forward_features(torch.zeros(1, 3, 64, 96))
        assert f.shape == (1, 1280, 2, 3)
        assert m(torch.zeros(2, 3, 64, 64)).shape == (2, 1000)
        assert m.forward_head(f, pre_logits=True).shape == (1, 1280)


def test_lite0_matches_timm_module_for_module():
    timm = pytest.importorskip("timm")  # the reference implementation (optional dependency)
    torch.set_num_threads(1)
    ref = timm.create_model("efficientnet_lite0", pretrained=False).eval()
    ours = EfficientNetLite0().eval()
    rk, ok = list(ref.state_dict().items()), list(ours.state_dict().items())
    assert [(k, tuple(v.shape)) for k, v in rk] == [(k, tuple(v.shape)) for k, v in ok]
    torch.manual_seed(0)
    sd = {k: (torch.randn_like(v) * 0.1 + (1.0 if k.endswith("running_var") else 0.0)).abs()
          if v.is_floating_point() else v for k, v in rk}
    ref.load_state_dict(sd)
    ours.load_state_dict(sd)
    x = torch.randn(2, 3, 96, 128)
    with torch.inference_mode():
        assert torch.equal(ref.forward_features(x), ours.forward_features(x))
        assert torch.allclose(ref(x), ours(x), rtol=0, atol=1e-6)
