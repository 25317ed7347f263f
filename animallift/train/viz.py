"""Validation sheet: predictions next to ground truth, one row per validation sample, as a PNG.

Columns: input photo | GT texture | predicted texture (phase "ae": the autoencoder's reconstruction; phase
"joint": sampled by the texture flow, seeded) | GT fur density | predicted fur density | per-vertex error of
the predicted mesh (side view, canonical +X right / +Z up, colour = L1 error in cm).
"""
from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import torch

from animallift.train._io import atomic_write_bytes


@torch.no_grad()
def predict_for_sheet(model, batch: dict, phase: str, seed: int = 0) -> dict[str, np.ndarray]:
    """Predictions of ``model`` (unwrapped, eval mode) for a batch -> numpy arrays for :func:`write_sheet`."""
    out: dict[str, np.ndarray] = {}
    if phase == "ae":
        out["texture"] = model.decode_texture(model.encode_texture(batch["texture"])).cpu().numpy()
        return out
    enc = model.encode(batch["image"])
    out["vertices"] = model.predict_geometry(enc).cpu().numpy()
    if getattr(model, "fur", None) is not None or getattr(model, "fur_flow", None) is not None:
        _, density = model.predict_fur(enc)
        out["fur_density"] = density.cpu().numpy()
    if model.texture_needs_descriptor and batch.get("coat_descriptor") is None:
        return out  # a descriptor-conditioned flow is trained (and previewed) by `pipeline train-texture`
    z = model.sample_texture_latent(enc, seed=seed, descriptor=batch.get("coat_descriptor"))
    out["texture"] = model.decode_texture(z).cpu().numpy()
    return out


def _rgb(x: np.ndarray) -> np.ndarray:
    return np.clip(np.transpose(x, (1, 2, 0)), 0.0, 1.0)


def write_sheet(path: str | Path, batch: dict, pred: dict[str, np.ndarray], title: str = "") -> None:
    """Draw the sheet for the first B samples of ``batch`` (CPU tensors) and ``pred`` and save it atomically."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = batch["image"].shape[0]
    cols = ["input", "GT texture", "pred texture", "GT density", "pred density", "vertex error (cm)"]
    fig, axes = plt.subplots(n, len(cols), figsize=(2.0 * len(cols), 2.0 * n + 0.4), squeeze=False)
    gt_density = batch["fur_density"].cpu().numpy()
    dmax = max(float(gt_density.max()), 1e-6)
    for i in range(n):
        row = axes[i]
        row[0].imshow(_rgb(batch["image"][i].cpu().numpy()))
        row[1].imshow(_rgb(batch["texture"][i].cpu().numpy()))
        if "texture" in pred:
            row[2].imshow(_rgb(pred["texture"][i]))
        row[3].imshow(gt_density[i], vmin=0, vmax=dmax, cmap="magma")
        if "fur_density" in pred:
            row[4].imshow(pred["fur_density"][i], vmin=0, vmax=dmax, cmap="magma")
        if "vertices" in pred:
            gt = batch["vertices"][i].cpu().numpy()
            err = np.abs(pred["vertices"][i] - gt).sum(-1) * 100.0
            order = np.argsort(gt[:, 1])  # draw the far side (−Y, the animal's right) first
            sc = row[5].scatter(gt[order, 0], gt[order, 2], c=err[order], s=1.5, cmap="viridis", vmin=0,
                                vmax=max(float(np.percentile(err, 99)), 1e-3))
            row[5].set_aspect("equal")
            fig.colorbar(sc, ax=row[5], fraction=0.046, pad=0.02).ax.tick_params(labelsize=6)
        for j, ax in enumerate(row):
            ax.set_xticks([])
            ax.set_yticks([])
            if i == 0:
                ax.set_title(cols[j], fontsize=8)
    if title:
        fig.suptitle(title, fontsize=9)
    # fixed margins: tight_layout costs seconds per sheet on CPU
    fig.subplots_adjust(left=0.01, right=0.97, bottom=0.01, top=0.92 if n > 1 else 0.82, wspace=0.08, hspace=0.08)
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=80)
    plt.close(fig)
    atomic_write_bytes(path, buf.getvalue())
