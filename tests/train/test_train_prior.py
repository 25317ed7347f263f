"""pipeline train-prior: features from the pipeline's own stages, resumable cache, a head the stage runs."""
import json

import numpy as np
import pytest

from tests.train._train_data import write_tiny_dataset


@pytest.fixture(scope="module")
def tiny(tmp_path_factory, template):
    return write_tiny_dataset(tmp_path_factory.mktemp("prior") / "data", template, n=8, image_res=64,
                              texture_res=32, fur_res=8, points=4)


def test_train_prior_end_to_end_and_the_stage_uses_the_head(tmp_path, tiny, monkeypatch, capsys):
    from animallift.cli import main
    from animallift.train import prior_geometry

    run = tmp_path / "run"
    assert main(["train-prior", "--data", str(tiny), "--out", str(run), "--steps", "20", "--batch-size", "4",
                 "--no-progress"]) == 0
    summary = json.loads((run / "summary.json").read_text())
    assert summary["train_rows"] >= 4 and summary["val_rows"] >= 1
    assert (run / "final" / "model.safetensors").is_file() and (run / "loss_curve.png").is_file()
    assert "best val vertex L1" in capsys.readouterr().out

    # the second run reads the cached features: no stage runs again
    def no_stages(*a, **k):
        raise AssertionError("features were rebuilt")

    monkeypatch.setattr("animallift.evaluate.pipeline_predictor.PipelinePredictor.run_stages", no_stages)
    again = prior_geometry.train_prior(prior_geometry.PriorTrainOptions(data=[tiny], out=run, steps=5,
                                                                         batch_size=4, progress=False))
    assert again["train_rows"] == summary["train_rows"]
    monkeypatch.undo()

    from animallift.evaluate.pipeline_predictor import PipelinePredictor

    img = next((tiny / "samples").glob("*/image.png"))
    learned = PipelinePredictor(overrides=("geometry.shape_prior=learned", f"geometry.prior_head={run / 'final'}"),
                                outputs=("geometry",)).run_stages(img)["geometry"]
    assert learned.vertices.shape == (len(learned.vertices), 3) and learned.prior_gate.shape == (1,)
    assert 0.0 < float(learned.prior_gate[0]) < 1.0


def test_learned_without_a_head_is_one_clear_error(tmp_path, tiny):
    from animallift.errors import InputError
    from animallift.evaluate.pipeline_predictor import PipelinePredictor

    img = next((tiny / "samples").glob("*/image.png"))
    with pytest.raises(InputError, match="prior_head"):
        PipelinePredictor(overrides=("geometry.shape_prior=learned",), outputs=("geometry",)).run_stages(img)


def test_prior_replacement_gives_sure_readings(template):
    from animallift.train.prior_geometry import PriorTrainOptions, _replace_priors

    rng = np.random.default_rng(0)
    n, k = 200, 29
    batch = {"target": rng.normal(size=(n, k)), "breed_coeffs": np.zeros((n, k)), "rec_probs": np.full((n, 6), 1 / 6),
             "confidence": np.full((n, 1), 0.1), "animal_mass": np.full((n, 1), 0.5),
             "species": rng.integers(0, 6, n)}
    opts = PriorTrainOptions(data=[], out=None, gt_prior_share=0.5, wrong_prior_share=0.25, prior_noise=0.0)
    learned = np.ones(k, bool)
    learned[5] = False
    out = _replace_priors(batch, rng, opts, np.ones(k), learned)
    changed = out["confidence"][:, 0] > 0.1
    assert 0.6 < changed.mean() < 0.9 and (out["confidence"][changed, 0] >= 0.36 - 1e-9).all()
    right = np.isclose(out["breed_coeffs"][:, 0], batch["target"][:, 0])
    assert 0.35 < right.mean() < 0.65  # noise 0: the right rows carry the GT coefficients exactly
    assert (out["rec_probs"][right].argmax(1) == batch["species"][right]).all()
    wrong = changed & ~right
    assert (out["rec_probs"][wrong].argmax(1) != batch["species"][wrong]).all()
    assert (out["breed_coeffs"][:, 5] == 0).all()  # a key the data never varies keeps the reading's value
    assert (batch["confidence"] == 0.1).all()  # the input batch is not modified


def test_feature_cache_key_follows_the_network(tmp_path):
    import yaml

    from animallift.train.prior_geometry import _pipeline_digest
    from tests.reliability.reliability_support import tiny_pipeline_data

    keys = []
    for seed in (0, 0, 1):
        data = tiny_pipeline_data()
        for st in data["stages"].values():
            if "init_seed" in st["params"]:
                st["params"]["init_seed"] = seed
        path = tmp_path / f"pipe{seed}.yaml"
        path.write_text(yaml.safe_dump(data, sort_keys=False))
        keys.append(_pipeline_digest(path))
    assert keys[0] == keys[1] != keys[2]


@pytest.mark.slow  # a training run per option (~10 s); the end-to-end run stays in the default suite
def test_cli_options_reach_the_training(tmp_path, tiny):
    from animallift.cli import main

    run = tmp_path / "run"
    assert main(["train-prior", "--data", str(tiny), "--out", str(run), "--steps", "3", "--batch-size", "4",
                 "--no-feature", "--gt-prior-share", "0.5", "--wrong-prior-share", "0", "--no-progress"]) == 0
    opts = json.loads((run / "summary.json").read_text())["options"]
    assert (opts["use_feature"], opts["gt_prior_share"], opts["wrong_prior_share"]) == (False, 0.5, 0.0)
    cfg = json.loads((run / "final" / "config.json").read_text())
    assert cfg.get("use_feature", cfg.get("config", {}).get("use_feature")) is False


def test_cli_refuses_shares_over_one(tmp_path, tiny, capsys):
    from animallift.cli import main

    run = tmp_path / "run"
    assert main(["train-prior", "--data", str(tiny), "--out", str(run), "--gt-prior-share", "0.8",
                 "--wrong-prior-share", "0.4", "--no-progress"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "--wrong-prior-share" in err[0] and not run.exists()


@pytest.mark.slow  # a training run (~10 s); the end-to-end run stays in the default suite
def test_recognizer_only_flag(tmp_path, tiny):
    from animallift.cli import main

    run = tmp_path / "run"
    assert main(["train-prior", "--data", str(tiny), "--out", str(run), "--steps", "3", "--batch-size", "4",
                 "--recognizer-only", "--no-progress"]) == 0
    cfg = json.loads((run / "final" / "config.json").read_text())
    assert cfg["use_head"] is False and cfg["use_feature"] is False
