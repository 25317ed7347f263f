"""Run folder checkpoints: RUN/checkpoints/step_NNNNNNN/ + RUN/latest.json, written so a kill never leaves a
half checkpoint visible.

A checkpoint folder holds the model helper's files (model.safetensors, config.json with template_digest) and the
training state (train_state.safetensors/json, see state.py). It is assembled in a temp folder and renamed into
place; latest.json is replaced after the rename. RUN/final/ (the last checkpoint of a finished run) is what
``pipeline run`` loads.
"""
from __future__ import annotations

import shutil
from pathlib import Path

import torch

from animallift.train._io import atomic_write_json, read_json
from animallift.train.state import save_train_state

LATEST = "latest.json"


def checkpoint_dir(run: Path, step: int) -> Path:
    return run / "checkpoints" / f"step_{step:07d}"


def save_run_checkpoint(run: Path, model, optimizer, step: int, phase: str, extra: dict,
                        generator: torch.Generator | None, keep: int = 3) -> Path:
    """Write checkpoint ``step`` (model + optimiser + RNG + generator + ``extra``) and point latest.json at it;
    keep the newest ``keep`` checkpoints (0 keeps all)."""
    from animallift.model import save_checkpoint

    final = checkpoint_dir(run, step)
    tmp = final.with_name(f".tmp-{final.name}")
    if tmp.exists():
        shutil.rmtree(tmp)
    tmp.mkdir(parents=True)
    save_checkpoint(tmp, model, extra={"step": step, "phase": phase})
    extra = dict(extra)
    if generator is not None:
        extra["generator_state"] = generator.get_state().tolist()
    save_train_state(tmp, optimizer, step, phase, extra)
    if final.exists():
        shutil.rmtree(final)
    tmp.rename(final)
    atomic_write_json(run / LATEST, {"step": step, "phase": phase, "path": str(final.relative_to(run))})
    if keep > 0:
        older = sorted(p for p in (run / "checkpoints").glob("step_*") if p.is_dir() and p != final)
        for p in older[: max(0, len(older) - (keep - 1))]:
            shutil.rmtree(p, ignore_errors=True)
    return final


def latest_checkpoint(run: Path) -> Path | None:
    """The folder latest.json points at, or None when the run has none."""
    if not (run / LATEST).is_file():
        return None
    path = run / read_json(run / LATEST, "run pointer")["path"]
    return path if path.is_dir() else None


def publish_final(run: Path, checkpoint: Path) -> Path:
    """Copy the model files of ``checkpoint`` to RUN/final/ (atomically, by folder rename)."""
    final = run / "final"
    tmp = run / ".tmp-final"
    if tmp.exists():
        shutil.rmtree(tmp)
    tmp.mkdir()
    for name in ("model.safetensors", "config.json"):
        shutil.copy2(checkpoint / name, tmp / name)
    if final.exists():
        shutil.rmtree(final)
    tmp.rename(final)
    return final
