"""Typed config: the shipped yaml files load, unknown keys and bad types are rejected clearly."""

import pytest

from animallift.model import ConfigError, build_model, config_from_dict, config_to_dict, load_config
from animallift.model.dinov2 import WeightsError

from model_fixtures import CONFIGS


@pytest.mark.parametrize("name", ["paper", "cpu", "tiny"])
def test_shipped_configs_load_and_round_trip(name):
    cfg = load_config(CONFIGS / f"{name}.yaml")
    assert config_from_dict(config_to_dict(cfg)) == cfg


def test_paper_and_cpu_values():
    p = load_config(CONFIGS / "paper.yaml")
    assert (p.encoder.name, p.encoder.intermediate_layers, p.fur.grid, p.fur.strand_points) == \
        ("dinov2_vits14", [3, 7], 512, 64)
    assert (p.autoencoder.resolution, p.autoencoder.latent_channels) == (1024, 8)
    assert p.autoencoder.resolution // 2 ** (len(p.autoencoder.channels) - 1) == 64
    assert (p.flow.cfg_dropout, p.flow.cfg_scale, p.flow.steps) == (0.1, 3.0, 50)
    assert (p.loss.w_mesh, p.loss.w_fur, p.loss.w_tex, p.loss.fur_fg_weight) == (10.0, 1.0, 1.0, 2.0)
    c = load_config(CONFIGS / "cpu.yaml")
    assert c.encoder.name == "efficientnet_lite0" and c.flow.channels == [32, 64, 128]
    assert c.autoencoder.resolution // 16 == 32 and (c.fur.grid, c.fur.strand_points) == (128, 16)


def test_unknown_key_is_rejected_with_a_hint(tmp_path):
    p = tmp_path / "c.yaml"
    p.write_text("flow:\n  cfg_scal: 2.0\n")
    with pytest.raises(ConfigError, match=r"unknown config key 'flow.cfg_scal'; did you mean 'cfg_scale'"):
        load_config(p)
    with pytest.raises(ConfigError, match="unknown config key 'decoder'"):
        config_from_dict({"decoder": {}})


def test_bad_types_and_values():
    with pytest.raises(ConfigError, match=r"fur.grid: expected int, got str"):
        config_from_dict({"fur": {"grid": "big"}})
    with pytest.raises(ConfigError, match=r"fur.grid 100 must be divisible"):
        config_from_dict({"fur": {"grid": 100}})
    with pytest.raises(ConfigError, match="multiple of 14"):
        config_from_dict({"encoder": {"name": "dinov2_vits14", "input_size": 256}})
    with pytest.raises(ConfigError, match="flow.mode 'diffusion' unknown"):
        config_from_dict({"flow": {"mode": "diffusion"}})
    assert config_from_dict({"loss": {"lambda_reg": 1}}).loss.lambda_reg == 1.0  # int accepted for float
    # the validator the pipeline's params use (animallift.typed_data): NaN refused, list items checked
    with pytest.raises(ConfigError, match=r"flow.cfg_scale: must be a finite number, got nan"):
        config_from_dict({"flow": {"cfg_scale": float("nan")}})
    with pytest.raises(ConfigError, match=r"flow.channels\[1\]: expected int, got str 'x'"):
        config_from_dict({"flow": {"channels": [32, "x", 128]}})


def test_missing_file(tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        load_config(tmp_path / "nope.yaml")


def test_paper_config_needs_dinov2_weights(template):
    with pytest.raises(WeightsError, match="needs local weights"):
        build_model(load_config(CONFIGS / "paper.yaml"), template)
