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
import uuid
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


def _normal_mode() -> int:
    """0666 & ~umask, read without changing the umask where Linux allows (threads may be writing)."""
    try:
        with open("/proc/self/status") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return 0o666 & ~int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    mask = os.umask(0o022)
    os.umask(mask)
    return 0o666 & ~mask


def _tmp_path(directory: Path, name: str) -> Path:
    """A unique temporary name beside ``name`` (not created: the writer creates it with normal permissions,
    where mkstemp would leave the checkpoint 0600)."""
    return directory / f".{name}.{uuid.uuid4().hex[:12]}.tmp"


def save_checkpoint(directory: str | Path, model: AnimalLiftModel, cfg=None, template_digest: str | None = None,
                    extra: dict | None = None, half: bool = False, inference_only: bool = False) -> Path:
    """Write model.safetensors + config.json into `directory` (created if needed); returns the directory.

    cfg defaults to model.cfg, template_digest to model.template_digest; `extra` (JSON-able, e.g. the training
    step) is stored verbatim under "extra". ``half`` stores floating tensors as float16 (shipped weights: half
    the size; loading casts back to the model's float32). ``inference_only`` leaves out what only training
    uses (the texture AE's encoder), for shipped weights; such a checkpoint predicts but cannot resume phase 1."""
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
    os.chmod(tmp_w, _normal_mode())  # safetensors creates 0600: a shared checkpoint must be readable
    meta = {"format": FORMAT, "schema_version": SCHEMA_VERSION, "config": config_to_dict(cfg),
            "template_digest": digest, "weights_sha256": _sha256(tmp_w), "encoder_weights": info,
            "storage_dtype": "float16" if half else "float32", "omitted_for_inference": list(training_only),
            "extra": extra or {}}
    tmp_c = _tmp_path(directory, CONFIG)
    tmp_c.write_text(json.dumps(meta, indent=1, sort_keys=True))
    os.replace(tmp_w, directory / WEIGHTS)
    os.replace(tmp_c, directory / CONFIG)
    return directory


_RETRAIN = "re-save it, or point checkpoint at a directory written by `pipeline train`"


def read_checkpoint_meta(directory: str | Path) -> dict:
    """config.json of a checkpoint as a dict (raises CheckpointError if absent, unreadable or not ours)."""
    directory = Path(directory)
    if not directory.is_dir():
        raise CheckpointError(f"checkpoint {directory} is not a directory; point checkpoint at a directory with "
                              f"{WEIGHTS} + {CONFIG} (written by `pipeline train`)")
    path = directory / CONFIG
    if not path.is_file():
        what = "is empty: " if not any(directory.iterdir()) else ""
        raise CheckpointError(f"checkpoint {directory} {what}{CONFIG} missing; point checkpoint at a directory "
                              f"written by `pipeline train` ({WEIGHTS} + {CONFIG})")
    try:
        meta = json.loads(path.read_text())
    except (OSError, UnicodeDecodeError, ValueError) as exc:
        raise CheckpointError(f"checkpoint {directory}: {CONFIG} is unreadable ({type(exc).__name__}); "
                              f"{_RETRAIN}") from None
    if not isinstance(meta, dict) or meta.get("format") != FORMAT:
        got = meta.get("format") if isinstance(meta, dict) else type(meta).__name__
        raise CheckpointError(f"checkpoint {directory}: {CONFIG} is not an AnimalLift checkpoint config "
                              f"(format {got!r}); {_RETRAIN}")
    if meta.get("schema_version") != SCHEMA_VERSION:
        raise CheckpointError(f"checkpoint {directory}: {CONFIG} has schema version {meta.get('schema_version')}, "
                              f"this code reads {SCHEMA_VERSION}; retrain or use the matching AnimalLift version")
    missing = [k for k in ("config", "template_digest", "weights_sha256") if k not in meta]
    if missing:
        raise CheckpointError(f"checkpoint {directory}: {CONFIG} lacks {', '.join(missing)}; {_RETRAIN}")
    return meta


MAX_HEADER_BYTES = 16 << 20
"""A safetensors header (the JSON index of the tensors) larger than this is not one of ours."""


def _check_header(directory: Path, wpath: Path, model) -> None:
    """CheckpointError unless the weights file's header lists at most the model's tensors, each of the shape the
    config builds: read from the header alone (a crafted file cannot make us allocate what it claims)."""
    import struct

    with open(wpath, "rb") as fh:
        head = fh.read(8)
        size = struct.unpack("<Q", head)[0] if len(head) == 8 else -1
        if not 0 < size <= MAX_HEADER_BYTES:
            raise CheckpointError(f"checkpoint {directory}: {WEIGHTS} has a header of {size} bytes (at most "
                                  f"{MAX_HEADER_BYTES}); not a checkpoint of ours, {_RETRAIN}")
        try:
            header = json.loads(fh.read(size))
        except (UnicodeDecodeError, ValueError):
            raise CheckpointError(f"checkpoint {directory}: {WEIGHTS} header does not decode; {_RETRAIN}") from None
    if not isinstance(header, dict):
        raise CheckpointError(f"checkpoint {directory}: {WEIGHTS} header is not a tensor index; {_RETRAIN}")
    expected = {k: tuple(v.shape) for k, v in model.state_dict().items()}
    tensors = {k: v for k, v in header.items() if k != "__metadata__"}
    if len(tensors) > len(expected):
        raise CheckpointError(f"checkpoint {directory}: {WEIGHTS} lists {len(tensors)} tensors, the config builds "
                              f"{len(expected)}; {_RETRAIN}")
    for name, info in tensors.items():
        shape = tuple(info.get("shape", ())) if isinstance(info, dict) else None
        if name in expected and shape != expected[name]:
            raise CheckpointError(f"checkpoint {directory}: tensor {name} has shape {shape}, the config builds "
                                  f"{expected[name]}; the weights do not fit their config.json, {_RETRAIN}")


def load_checkpoint(directory: str | Path, template, map_location: str | torch.device = "cpu") -> AnimalLiftModel:
    """Rebuild the model of `directory` for `template` (needs .vertices, .faces, .digest); eval mode.

    Raises TopologyMismatchError if the checkpoint was trained for another template topology, CheckpointError
    (one line naming the checkpoint and the fix) for a missing, empty, torn, truncated or inconsistent
    checkpoint — unreadable config.json, weights that do not decode, tensors missing or of the wrong shape —
    or changed package weights."""
    from safetensors import SafetensorError
    from safetensors.torch import load_file

    from .config import ConfigError

    directory = Path(directory)
    meta = read_checkpoint_meta(directory)
    digest = str(template.digest)
    if meta["template_digest"] != digest:
        raise TopologyMismatchError(
            f"checkpoint {directory} was trained for template digest {str(meta['template_digest'])[:12]}, but "
            f"the current template has digest {digest[:12]}; retrain it or load the matching template")
    wpath = directory / WEIGHTS
    if not wpath.is_file():
        raise CheckpointError(f"checkpoint {directory}: {WEIGHTS} missing; the checkpoint is incomplete "
                              f"({_RETRAIN})")
    if _sha256(wpath) != meta["weights_sha256"]:
        raise CheckpointError(f"checkpoint {directory}: {WEIGHTS} does not match {CONFIG} (sha256 differs): "
                              f"torn by an interrupted save or edited; {_RETRAIN}")
    try:
        cfg = config_from_dict(meta["config"])
    except (ConfigError, TypeError, ValueError, KeyError, AttributeError) as exc:
        raise CheckpointError(f"checkpoint {directory}: the model config in {CONFIG} is invalid "
                              f"({str(exc).splitlines()[0] if str(exc) else type(exc).__name__}); {_RETRAIN}") from None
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
    _check_header(directory, wpath, model)  # tensor count and shapes from the header, before any tensor is read
    try:
        state = load_file(str(wpath), device="cpu")
    except (SafetensorError, OSError, ValueError, RuntimeError) as exc:
        raise CheckpointError(f"checkpoint {directory}: {WEIGHTS} does not decode (truncated or damaged: "
                              f"{str(exc).splitlines()[0][:80]}); {_RETRAIN}") from None
    expected = model.state_dict()
    wrong = [k for k, v in state.items() if k in expected and tuple(v.shape) != tuple(expected[k].shape)]
    if wrong:
        raise CheckpointError(f"checkpoint {directory}: tensor {wrong[0]} has shape {tuple(state[wrong[0]].shape)}, "
                              f"the config builds {tuple(expected[wrong[0]].shape)} ({len(wrong)} such); the "
                              f"weights do not fit their config.json, {_RETRAIN}")
    result = model.load_state_dict(state, strict=False)
    omitted = omitted + tuple(meta.get("omitted_for_inference", ()))
    missing = [k for k in result.missing_keys if not k.startswith(omitted)]
    if missing or result.unexpected_keys:
        raise CheckpointError(f"checkpoint {directory} does not fit its own config: {len(missing)} missing, "
                              f"{len(result.unexpected_keys)} unexpected tensors "
                              f"(first: {(missing or result.unexpected_keys)[0]}); {_RETRAIN}")
    model.checkpoint_meta = meta
    return model.to(map_location).eval()
