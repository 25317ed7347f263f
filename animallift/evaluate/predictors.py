"""What gets evaluated: the model and two template baselines, behind one ``predict(image, sample)`` call.

* ``mean_template``: the template's mean shape (``load_template().vertices``), the per-texel mean texture and
  the per-cell mean groom of the *training* split; ignores the input.
* ``species_mean``: the same means taken per species over the training split, chosen by the sample's GT
  species (an oracle: it is told the species); a species absent from training falls back to the global mean.
* ``model``: the stages of a pipeline file (:mod:`animallift.evaluate.pipeline_predictor`: the code ``pipeline
  run`` executes), predictions brought to the GT resolutions (:func:`to_gt_resolution`).
"""
from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from animallift.errors import InputError
from animallift.evaluate.data import EvalDataset, EvalSample


@dataclass(frozen=True)
class Prediction:
    """A predicted asset at GT resolution: vertices float32 [N,3] (canonical, metres, zero pose);
    texture float32 [Ht,Wt,3] in [0,1]; fur_offsets float32 [Hf,Wf,S-1,3] metres; fur_density float32 [Hf,Wf]."""

    vertices: np.ndarray
    texture: np.ndarray
    fur_offsets: np.ndarray
    fur_density: np.ndarray


class _Mean:
    """Running float64 sums of textures, offsets and densities."""

    def __init__(self):
        self.n, self.tex, self.off, self.den, self.verts = 0, 0.0, 0.0, 0.0, 0.0

    def add(self, s: EvalSample) -> None:
        self.n += 1
        self.tex = self.tex + s.texture.astype(np.float64) / 255.0
        self.off = self.off + s.fur_offsets.astype(np.float64)
        self.den = self.den + s.fur_density.astype(np.float64)
        self.verts = self.verts + s.vertices.astype(np.float64)

    def prediction(self, vertices: np.ndarray | None) -> Prediction:
        v = self.verts / self.n if vertices is None else vertices
        return Prediction(np.asarray(v, np.float32), (self.tex / self.n).astype(np.float32),
                          (self.off / self.n).astype(np.float32), (self.den / self.n).astype(np.float32))


@dataclass(frozen=True)
class TrainingMeans:
    """Global and per-species mean predictions over a training split."""

    overall: Prediction
    per_species: dict[str, Prediction]
    count: int

    @classmethod
    def from_samples(cls, samples: Iterable[EvalSample], template_vertices: np.ndarray | None) -> TrainingMeans:
        """template_vertices: the template's mean shape for the geometry; None uses the mean training mesh."""
        overall, per = _Mean(), {}
        for s in samples:
            overall.add(s)
            per.setdefault(s.species, _Mean()).add(s)
        if overall.n == 0:
            raise InputError("the training split is empty; the mean-template baselines need training samples "
                             "(generate them with `pipeline datagen`)")
        # the species oracle uses its species' mean mesh; the mean template keeps the template's own mean shape
        return cls(overall.prediction(template_vertices),
                   {k: m.prediction(None) for k, m in sorted(per.items())}, overall.n)

    @classmethod
    def from_dataset(cls, ds: EvalDataset, split: str, template_vertices: np.ndarray | None,
                     limit: int | None = None) -> TrainingMeans:
        return cls.from_samples(ds.iter_split(split, limit), template_vertices)


class MeanTemplatePredictor:
    name = "mean_template"

    def __init__(self, means: TrainingMeans):
        self.means = means

    def predict(self, image: np.ndarray, sample: EvalSample | None) -> Prediction:
        return self.means.overall


class SpeciesMeanPredictor:
    name = "species_mean"

    def __init__(self, means: TrainingMeans):
        self.means = means

    def predict(self, image: np.ndarray, sample: EvalSample | None) -> Prediction:
        if sample is None:
            raise InputError("species_mean needs the GT species; it cannot run on unlabeled photos")
        return self.means.per_species.get(sample.species, self.means.overall)


def to_gt_resolution(tex: np.ndarray, off: np.ndarray, den: np.ndarray, sample: EvalSample):
    """Resample model-resolution texture [h,w,3] / fur [hf,wf,P,3] / density to the sample's GT grids."""
    from animallift.train.resample import resample_fur_grid, resample_strand_points, resize_texture

    ht = sample.texture.shape[0]
    if tex.shape[0] != ht:
        tex = resize_texture(torch.from_numpy(tex).permute(2, 0, 1).contiguous(), ht).permute(1, 2, 0).numpy()
    hf, wf, p_gt = sample.fur_offsets.shape[:3]
    if off.shape[2] != p_gt:
        off = resample_strand_points(off, p_gt + 1)
    if off.shape[:2] != (hf, wf):
        off, den, _ = resample_fur_grid(off, den, np.ones(off.shape[:2], bool), (hf, wf))
    return tex, off, den
