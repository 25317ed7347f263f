"""Training state for exact resume, without pickle: tensors in safetensors, everything else in JSON.

``train_state.safetensors`` holds the AdamW moments (``optim.<param index>.<key>``) and the RNG states
(``rng.torch``, ``rng.cuda.<device>``, ``rng.numpy``); ``train_state.json`` holds the step, the phase, the
optimiser's param-group hyper-parameters, the non-tensor per-parameter state, numpy's and Python's RNG
positions, and whatever the loop adds under ``extra``.
"""
from __future__ import annotations

import json
import random
from pathlib import Path

import numpy as np
import torch

from animallift.errors import InputError
from animallift.train._io import atomic_write_bytes, atomic_write_json, read_json

STATE_TENSORS = "train_state.safetensors"
STATE_JSON = "train_state.json"
STATE_VERSION = 1


def _jsonable(value):
    if isinstance(value, tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, list):
        return [_jsonable(v) for v in value]
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    return value


def optimizer_state(optimizer: torch.optim.Optimizer) -> tuple[dict[str, torch.Tensor], dict]:
    """Split ``optimizer.state_dict()`` into tensors (``optim.<i>.<key>``) and a JSON-able rest."""
    sd = optimizer.state_dict()
    tensors, scalars = {}, {}
    for pid, st in sd["state"].items():
        for key, value in st.items():
            if torch.is_tensor(value):
                tensors[f"optim.{pid}.{key}"] = value.detach().cpu().contiguous()
            else:
                scalars.setdefault(str(pid), {})[key] = value
    groups = [{k: _jsonable(v) for k, v in g.items()} for g in sd["param_groups"]]
    return tensors, {"param_groups": groups, "scalars": scalars}


def load_optimizer_state(optimizer: torch.optim.Optimizer, tensors: dict[str, torch.Tensor], meta: dict) -> None:
    """Inverse of :func:`optimizer_state` (tensors moved to each parameter's device by torch)."""
    state: dict[int, dict] = {}
    for name, value in tensors.items():
        if name.startswith("optim."):
            _, pid, key = name.split(".", 2)
            state.setdefault(int(pid), {})[key] = value
    for pid, st in meta.get("scalars", {}).items():
        state.setdefault(int(pid), {}).update(st)
    groups = []
    for g in meta["param_groups"]:
        g = dict(g)
        if "betas" in g:
            g["betas"] = tuple(g["betas"])
        groups.append(g)
    current = optimizer.state_dict()["param_groups"]
    if [len(g["params"]) for g in current] != [len(g["params"]) for g in groups]:
        raise InputError("checkpoint optimiser does not match this model's parameter groups; resume with the "
                         "same config, or start a new run without --resume")
    optimizer.load_state_dict({"state": state, "param_groups": groups})


def rng_state() -> tuple[dict[str, torch.Tensor], dict]:
    """Every global RNG the training process reads: torch (CPU, each CUDA device), numpy, Python."""
    tensors = {"rng.torch": torch.get_rng_state()}
    if torch.cuda.is_available() and torch.cuda.is_initialized():
        for i, s in enumerate(torch.cuda.get_rng_state_all()):
            tensors[f"rng.cuda.{i}"] = s
    kind, keys, pos, has_gauss, gauss = np.random.get_state()
    tensors["rng.numpy"] = torch.from_numpy(np.asarray(keys, dtype=np.uint32).view(np.int32).copy())
    version, pystate, pygauss = random.getstate()
    meta = {"numpy": {"kind": kind, "pos": int(pos), "has_gauss": int(has_gauss), "gauss": float(gauss)},
            "python": {"version": version, "state": list(pystate), "gauss": pygauss}}
    return tensors, meta


def set_rng_state(tensors: dict[str, torch.Tensor], meta: dict) -> None:
    torch.set_rng_state(tensors["rng.torch"])
    cuda = sorted((k for k in tensors if k.startswith("rng.cuda.")), key=lambda k: int(k.rsplit(".", 1)[1]))
    if cuda and torch.cuda.is_available():
        torch.cuda.set_rng_state_all([tensors[k] for k in cuda][: torch.cuda.device_count()])
    npm = meta["numpy"]
    keys = tensors["rng.numpy"].numpy().view(np.uint32)
    np.random.set_state((npm["kind"], keys, npm["pos"], npm["has_gauss"], npm["gauss"]))
    py = meta["python"]
    random.setstate((py["version"], tuple(py["state"]), py["gauss"]))


def save_train_state(folder: str | Path, optimizer: torch.optim.Optimizer | None, step: int, phase: str,
                     extra: dict | None = None) -> None:
    """Write train_state.{safetensors,json} into ``folder`` (atomically, file by file)."""
    from safetensors.torch import save

    folder = Path(folder)
    tensors, rng_meta = rng_state()
    meta = {"version": STATE_VERSION, "step": int(step), "phase": phase, "rng": rng_meta, "extra": extra or {}}
    if optimizer is not None:
        opt_tensors, meta["optimizer"] = optimizer_state(optimizer)
        tensors.update(opt_tensors)
    atomic_write_bytes(folder / STATE_TENSORS, save(tensors))
    atomic_write_json(folder / STATE_JSON, meta)


def read_train_state(folder: str | Path) -> tuple[dict[str, torch.Tensor], dict]:
    """(tensors, meta) of a checkpoint folder; InputError when it has no training state."""
    from safetensors.torch import load_file

    folder = Path(folder)
    if not (folder / STATE_TENSORS).is_file() or not (folder / STATE_JSON).is_file():
        raise InputError(f"checkpoint {folder} has no training state ({STATE_JSON}); it cannot be resumed")
    meta = read_json(folder / STATE_JSON, "training state")
    if meta.get("version") != STATE_VERSION:
        raise InputError(f"{folder / STATE_JSON}: state version {meta.get('version')} unsupported")
    return load_file(str(folder / STATE_TENSORS)), meta


def state_digest(meta: dict) -> str:
    """Short JSON digest of a state's meta (for logs and tests)."""
    import hashlib

    return hashlib.sha256(json.dumps(meta, sort_keys=True).encode()).hexdigest()[:16]
