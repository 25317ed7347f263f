"""Checkpoint I/O: DIR/model.safetensors + DIR/config.json (no pickle).

config.json = {"format": "animallift-checkpoint", "schema_version", "config": <ModelConfig as plain data>,
               "template_digest", "weights_sha256": <sha256 of model.safetensors>,
               "encoder_weights": {"source", "sha256", "omitted_prefixes"} | null, "extra": {...}}
When the encoder's frozen part holds package-provided ImageNet weights (EfficientNet-Lite0 from PyPI), those
tensors are NOT written; config.json records the package and the weight file's sha256 instead, and loading
rebuilds them from the installed package (and refuses a package whose file differs).
Both files are written to temporary names and moved into place with os.replace, model.safetensors first;
config.json names the sha256 of the weights, so a torn pair is detected on load.
"""

from __future__ import annotations

import copy
import json
import os
import tempfile
from pathlib import Path

import torch

from animallift.errors import AnimalLiftError, TopologyMismatchError

from .animallift_model import AnimalLiftModel, build_model
from .config import SCHEMA_VERSION, config_from_dict, config_to_dict

FORMAT = "animallift-checkpoint"
WEIGHTS = "model.safetensors"
CONFIG = "config.json"


class CheckpointError(AnimalLiftError):
    """A checkpoint directory is missing, incomplete or inconsistent."""


def _sha256(path: Path) -> str:
    from animallift.imaging import file_digest

    return file_digest(path)


INFERENCE_OMITS = ("ae.encoder.",)
"""State prefixes that inference never reads (the AE encoder only makes training latents)."""


def _package_weights_info(model: AnimalLiftModel) -> dict | None:
    enc = model.encoder
    if not getattr(enc, "package_weights", False):
        return None
    from .efficientnet import LITE0_PACKAGE, lite0_weights_sha256
    return {"source": LITE0_PACKAGE, "sha256": lite0_weights_sha256(),
            "omitted_prefixes": ["encoder." + p for p in enc.frozen_state_prefixes()]}


def _tmp_path(directory: Path, name: str) -> Path:
    fd, tmp = tempfile.mkstemp(prefix=f".{name}.", suffix=".tmp", dir=directory)
    os.close(fd)
    return Path(tmp)


def save_checkpoint(directory: str | Path, model: AnimalLiftModel, cfg=None, template_digest: str | None = None,
                    extra: dict | None = None, half: bool = False, inference_only: bool = False) -> Path:
    """Write model.safetensors + config.json into `directory` (created if needed); returns the directory.

    cfg defaults to model.cfg, template_digest to model.template_digest; `extra` (JSON-able, e.g. the training
    step) is stored verbatim under "extra". ``half`` stores floating tensors as float16 (shipped weights: half
    the size; loading casts back to the model's float32). ``inference_only`` leaves out what only training
    uses (the texture AE's encoder), for shipped weights; such a checkpoint predicts but cannot resume stage 1."""
    from safetensors.torch import save_file

    directory = Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    cfg = cfg if cfg is not None else model.cfg
    digest = template_digest if template_digest is not None else model.template_digest
    if digest != model.template_digest:
        raise TopologyMismatchError(f"save_checkpoint: template digest {digest[:12]} differs from the model's "
                                    f"{model.template_digest[:12]}; pass the template the model was built with")
    info = _package_weights_info(model)
    omit = tuple(info["omitted_prefixes"]) if info else ()
    training_only = INFERENCE_OMITS if inference_only else ()
    omit = omit + training_only
    state = {k: v.detach().cpu().contiguous() for k, v in model.state_dict().items() if not k.startswith(omit)}
    if half:
        state = {k: (v.half() if v.is_floating_point() else v) for k, v in state.items()}
    tmp_w = _tmp_path(directory, WEIGHTS)
    save_file(state, str(tmp_w), metadata={"format": FORMAT})
    meta = {"format": FORMAT, "schema_version": SCHEMA_VERSION, "config": config_to_dict(cfg),
            "template_digest": digest, "weights_sha256": _sha256(tmp_w), "encoder_weights": info,
            "storage_dtype": "float16" if half else "float32", "omitted_for_inference": list(training_only),
            "extra": extra or {}}
    tmp_c = _tmp_path(directory, CONFIG)
    tmp_c.write_text(json.dumps(meta, indent=1, sort_keys=True))
    os.replace(tmp_w, directory / WEIGHTS)
    os.replace(tmp_c, directory / CONFIG)
    return directory


def read_checkpoint_meta(directory: str | Path) -> dict:
    """config.json of a checkpoint as a dict (raises CheckpointError if absent or not ours)."""
    path = Path(directory) / CONFIG
    if not path.is_file():
        raise CheckpointError(f"{directory} is not a checkpoint: {CONFIG} missing (train one with `pipeline train`)")
    meta = json.loads(path.read_text())
    if meta.get("format") != FORMAT:
        raise CheckpointError(f"{path} is not an AnimalLift checkpoint config (format {meta.get('format')!r})")
    if meta.get("schema_version") != SCHEMA_VERSION:
        raise CheckpointError(f"{path} has schema version {meta.get('schema_version')}, this code reads "
                              f"{SCHEMA_VERSION}; retrain or use the matching AnimalLift version")
    return meta


def load_checkpoint(directory: str | Path, template, map_location: str | torch.device = "cpu") -> AnimalLiftModel:
    """Rebuild the model of `directory` for `template` (needs .vertices, .faces, .digest); eval mode.

    Raises TopologyMismatchError if the checkpoint was trained for another template topology, CheckpointError
    for a missing/torn checkpoint or changed package weights."""
    from safetensors.torch import load_file

    directory = Path(directory)
    meta = read_checkpoint_meta(directory)
    digest = str(template.digest)
    if meta["template_digest"] != digest:
        raise TopologyMismatchError(
            f"checkpoint {directory} was trained for template digest {meta['template_digest'][:12]}, but the "
            f"current template has digest {digest[:12]}; retrain it or load the matching template")
    wpath = directory / WEIGHTS
    if not wpath.is_file():
        raise CheckpointError(f"{wpath} missing; the checkpoint is incomplete (re-save it)")
    if _sha256(wpath) != meta["weights_sha256"]:
        raise CheckpointError(f"{wpath} does not match {CONFIG} (sha256 differs); the checkpoint was torn "
                              "by an interrupted save, re-save it")
    cfg = config_from_dict(meta["config"])
    info = meta.get("encoder_weights")
    build_cfg = cfg
    if not info and cfg.encoder.name == "dinov2_vits14":
        # every encoder tensor is in model.safetensors: do not require the original local weight file
        build_cfg = copy.deepcopy(cfg)
        build_cfg.encoder.weights, build_cfg.encoder.allow_random_init = None, True
    model = build_model(build_cfg, template)
    model.cfg = cfg
    omitted: tuple[str, ...] = ()
    if info:
        now = _package_weights_info(model)
        if now is None or now["sha256"] != info["sha256"]:
            raise CheckpointError(f"checkpoint {directory} needs the encoder weights of {info['source']} "
                                  f"(sha256 {info['sha256'][:12]}); install exactly that package")
        omitted = tuple(info["omitted_prefixes"])
    state = load_file(str(wpath), device="cpu")
    result = model.load_state_dict(state, strict=False)
    omitted = omitted + tuple(meta.get("omitted_for_inference", ()))
    missing = [k for k in result.missing_keys if not k.startswith(omitted)]
    if missing or result.unexpected_keys:
        raise CheckpointError(f"checkpoint {directory} does not fit its own config: {len(missing)} missing, "
                              f"{len(result.unexpected_keys)} unexpected tensors "
                              f"(first: {(missing or result.unexpected_keys)[0]})")
    model.checkpoint_meta = meta
    return model.to(map_location).eval()
