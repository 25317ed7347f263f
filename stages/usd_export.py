"""usd_export: mesh + texture + strands -> a rigged USD asset (+ texture) and a preview sheet.

Domain code: :func:`animallift.usd.asset.write_asset` (SkelRoot, Skeleton, skinned Body, Fur curves,
UsdPreviewSurface) and :func:`animallift.synth.render.render.render_turntable` for the 6 preview views, shown
beside the preprocessed input photo. With a species prior in the model, the predicted species goes into the
SkelRoot's customData (``animallift:species``, ``animallift:species_probabilities``) and ``asset.json``.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from animallift.engine.codecs import DirectoryArtifact
from animallift.engine.params import param
from animallift.engine.stage import declare


@dataclass(frozen=True)
class UsdParams:
    format: Literal["usdc", "usda", "usdz"] = param("usdc", "layer format (usdz packs the texture inside)")
    up_axis: Literal["Y", "Z"] = param("Y", "up axis of the layer (canonical Z-up is converted)")
    name: str = param("animal", "file stem of the asset")
    preview: bool = param(True, "render preview.png (input photo + 6 turntable views)")
    preview_res: int = param(192, "pixels per preview view")


def _strands(strand_rebuild):
    from animallift.fur.strand_rebuild import Strands

    keys = ("points", "widths", "root_uv", "child_count", "face", "bary", "cell")
    return Strands(**{k: strand_rebuild[k] for k in keys})


def _preview(photo_chw: np.ndarray, vertices, template, texture: np.ndarray, strands, res: int) -> np.ndarray:
    """uint8 [2·res, 5·res, 3]: the input photo (left, 2x2 cells) beside 6 turntable views (3 x 2)."""
    import torch

    from animallift.synth.render.render import render_turntable
    from animallift.synth.render.scene import Strands as RenderStrands

    tex = texture.astype(np.float32) / 255.0
    rs = None
    if strands is not None and len(strands):
        h, w = tex.shape[:2]
        cols = np.clip((strands.root_uv[:, 0] * w).astype(int), 0, w - 1)
        rows = np.clip(((1.0 - strands.root_uv[:, 1]) * h).astype(int), 0, h - 1)
        rs = RenderStrands(points=strands.points, colors=tex[rows, cols], widths=strands.widths)
    views = render_turntable(vertices, template.faces, template.uv, template.uv_faces, tex, rs, res=res, ssaa=1)
    photo = torch.nn.functional.interpolate(torch.from_numpy(photo_chw)[None], size=(2 * res, 2 * res),
                                            mode="bilinear", antialias=True)[0].permute(1, 2, 0).numpy()
    grid = np.concatenate([np.concatenate(views[:3], 1), np.concatenate(views[3:], 1)], 0)
    sheet = np.concatenate([photo, grid], 1)
    return np.clip(np.rint(sheet * 255.0), 0, 255).astype(np.uint8)


def _species_info(geometry) -> dict:
    """{"species": name, "species_probabilities": {name: p}} of the geometry head's species prior, or {}."""
    from animallift.canon.morphology import SPECIES

    if "species_probs" not in geometry:
        return {}
    probs = {s: round(float(v), 4) for s, v in zip(SPECIES, geometry["species_probs"])}
    return {"species": max(probs, key=probs.get), "species_probabilities": probs}


def usd_export(p: UsdParams, *, encode, geometry, ae_decode, strand_rebuild, ctx) -> DirectoryArtifact:
    from animallift.atomic import atomic_write_json
    from animallift.canon.template import load_template
    from animallift.imaging import write_png
    from animallift.usd.asset import write_asset

    t = load_template()
    strands = _strands(strand_rebuild)
    info = _species_info(geometry)
    asset = write_asset(ctx.scratch / f"{p.name}.{p.format}", vertices=geometry["vertices"], faces=t.faces,
                        uv=t.uv, uv_faces=t.uv_faces, joints=geometry["joints"], skin_indices=t.skin_indices,
                        skin_weights=t.skin_weights, texture=ae_decode, strands=strands,
                        root_skin=(strand_rebuild["skin_indices"], strand_rebuild["skin_weights"]),
                        up_axis=p.up_axis, custom_data=info)
    outputs = {"usd": asset.path.relative_to(ctx.scratch).as_posix()}
    if info:
        atomic_write_json(ctx.scratch / "asset.json", info)
        outputs["metadata"] = "asset.json"
    if asset.texture is not None:
        outputs["texture"] = asset.texture.relative_to(ctx.scratch).as_posix()
    if p.preview:
        sheet = _preview(encode["image"], geometry["vertices"], t, ae_decode, strands, p.preview_res)
        write_png(ctx.scratch / "preview.png", sheet)
        outputs["preview"] = "preview.png"
    return DirectoryArtifact(ctx.scratch, outputs)


DECLARATION = declare(stage="usd_export", implementation="usd_skel_export", version="1",
                      inputs=("encode", "geometry", "ae_decode", "strand_rebuild"), params=UsdParams,
                      codec="directory", code=("animallift.stages.usd_export", "animallift.usd", "animallift.canon",
                                               "animallift.synth.render", "animallift.imaging",
                                               "animallift.atomic"),
                      fn=usd_export)
