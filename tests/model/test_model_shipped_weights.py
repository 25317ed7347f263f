"""The committed CPU weights load against this installation's canonical template and predict sane shapes.

If this fails after a change of the canonical template, the weights (and datasets) must be regenerated: MODEL.md.
"""
from pathlib import Path

import torch

from animallift.canon.template import load_template
from animallift.model import load_checkpoint

WEIGHTS = Path(__file__).resolve().parents[2] / "animallift" / "weights" / "cpu"


def test_shipped_weights_load_and_predict():
    t = load_template()
    m = load_checkpoint(WEIGHTS, t)
    with torch.inference_mode():
        enc = m.encode(torch.rand(1, 3, m.cfg.image_size, m.cfg.image_size, generator=torch.Generator().manual_seed(0)))
        v = m.predict_geometry(enc)
        off, dens = m.predict_fur(enc)
    assert v.shape == (1, t.num_vertices, 3) and torch.isfinite(v).all()
    assert (v - torch.as_tensor(t.vertices)).abs().max() < 1.0  # metres: a quadruped, not noise
    assert off.shape[1:3] == (m.cfg.fur.grid, m.cfg.fur.grid) and (dens >= 0).all()
