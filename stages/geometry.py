"""geometry: encoder features + what the recognizer read -> canonical mesh vertices (template topology), joints.

Domain code: :mod:`animallift.recognize.shape_prior`. The shape is a prior plus the learned head's residual:
- ``shape_prior: species_means`` — the species mean shapes stored in the head (means of its training renders),
  mixed by species probabilities from ``species_from``: ``recognize`` (the ImageNet recognizer, trained on real
  photos), ``head`` (the head's own classifier, trained on renders: the v1 behaviour) or ``fused`` (the two
  mixed by the recognizer's confidence c: c·p_recognizer + (1 − c)·p_head);
- ``shape_prior: breed_table`` — the shape of the breed-table entries (canon/breeds.yaml, fitted to their real
  measurements) under the recognizer's breed probabilities (its ``breed_top_k`` most likely breeds);
- ``shape_prior: learned`` — the prior-first head (model/prior_geometry.py, trained by ``pipeline
  train-prior`` on renders read by this pipeline): β = g · β_breed + (1 − g) · β_head + r, its gate g and
  residual r read from the recognizer's reading and the v1 head's feature, so it learns when the prior holds;
- ``shape_prior: confident_breeds`` — the two mixed by the recognizer's confidence c:
  c · breed_table + (1 − c) · species_means. On real photos the recognizer is sure (c 0.43–0.99 on the devset,
  median 0.78) and the asset takes the breed's measured shape — a bear's paws, a lion's mane, a fox's ears —
  which the head, trained on renders, does not produce for photos (it gives every photo a slender dog); on our
  renders the recognizer is unsure and the head, trained on them, keeps its lower CD-L1 (MODEL.md).
``residual`` scales the head's learned residual added to the species-means prior (0 = the prior alone);
``breed_residual`` the same for the breed-table prior.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from animallift.engine.stage import declare
from animallift.fields import param
from animallift.parts import Geometry
from animallift.recognize.recognition import Recognition
from animallift.stages._model import (Encoding, ModelParams, check_same_model, encoder_output, load_model,
                                      package_weight_files)


@dataclass(frozen=True)
class GeometryParams(ModelParams):
    shape_prior: Literal["learned", "confident_breeds", "species_means", "breed_table"] = param(
        "confident_breeds", "where the shape comes from (module docstring)")
    species_from: Literal["fused", "recognize", "head"] = param(
        "fused", "species probabilities that mix the species mean shapes (shape_prior species_means)")
    breed_top_k: int = param(5, "breeds of the recognizer mixed into the breed_table prior", ge=1, le=200)
    residual: float = param(1.0, "weight of the learned head's residual on the species-means prior", ge=0.0, le=2.0)
    breed_residual: float = param(0.0, "weight of the learned head's residual on the breed-table prior", ge=0.0,
                                  le=2.0)
    prior_head: str = param("", "folder of the prior-first head (`pipeline train-prior` RUN/final), read by "
                                "shape_prior learned", file=True)


def geometry(p: GeometryParams, *, encode: Encoding, recognize: Recognition) -> Geometry:
    """-> the canonical mesh; with a species prior in the model (config geometry.species) also the head's own
    species classifier, for comparison with the recognizer; with shape_prior learned also the prior's gate."""
    import torch

    from animallift.canon.morphology import SPECIES
    from animallift.recognize.shape_prior import breed_shape, confidence_blend, species_mix

    check_same_model(p, encode, "geometry")
    model, template = load_model(p)
    enc = encoder_output(encode)
    rec = recognize

    def residual() -> np.ndarray:  # the head's residual alone: species weights of zero mix no mean shape in
        zero = {s: torch.zeros(1) for s in SPECIES}
        return model.predict_geometry(enc, zero)[0].numpy() - model.geometry.mean_vertices.numpy()

    if p.shape_prior == "learned":
        from animallift.recognize.shape_prior import learned_shape

        v, gate, head_probs = learned_shape(model, template, enc, rec, p.breed_top_k, p.prior_head)
        return Geometry(v, template.regress_joints(v), head_probs, gate)
    with torch.inference_mode():
        head = model.predict_species(enc)
        head_probs = None if head is None else {s: float(v[0]) for s, v in head.items()}
        v_breed = v_species = None
        if p.shape_prior in ("breed_table", "confident_breeds"):
            v_breed = breed_shape(template, rec, p.breed_top_k)
            if p.breed_residual:
                v_breed = v_breed + p.breed_residual * residual()
        if p.shape_prior in ("species_means", "confident_breeds"):
            mix = species_mix(rec, head_probs, p.species_from)
            given = None if mix is None else {s: torch.tensor([w]) for s, w in mix.items()}
            v_species = model.predict_geometry(enc, given)[0].numpy()
            if p.residual != 1.0:
                v_species = v_species - (1.0 - p.residual) * residual()
    if v_breed is None or v_species is None:
        v = v_breed if v_species is None else v_species
    else:
        v = confidence_blend(rec, v_breed, v_species)
    v = np.asarray(v, np.float32)
    head = None if head_probs is None else np.array([head_probs.get(s, 0.0) for s in SPECIES], np.float32)
    return Geometry(vertices=v, joints=template.regress_joints(v), head_species_probs=head)


DECLARATION = declare(stage="geometry", implementation="model_geometry", version="4", fn=geometry,
                      files=package_weight_files)
