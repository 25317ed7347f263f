"""usd_export: mesh + texture + strands -> a rigged USD asset (+ texture) and a preview sheet.

Domain code: :class:`animallift.usd.animal.AnimalAsset` (the typed asset, built from the stages' outputs) and its
writer :func:`animallift.usd.asset.write_asset` (SkelRoot, Skeleton, skinned Body, Fur curves,
UsdPreviewSurface) and :func:`animallift.synth.render.render.render_turntable` for the 6 preview views, shown
beside the model's input crop with the recognizer's mask outline. What the recognizer read (species and their
probabilities, the top-3 breeds, its confidence, a warning when no animal was found) goes into the SkelRoot's
customData (``animallift:species``, ``animallift:species_probabilities``, ``animallift:breeds``,
``animallift:confidence``) and ``asset.json``. ``texture`` is any stage that yields a UV image (the photo coat by
default, ``ae_decode`` for the learned texture flow).
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from animallift.engine.codecs import DirectoryArtifact
from animallift.engine.stage import declare
from animallift.fields import param
from animallift.fur.strand_rebuild import SkinnedStrands
from animallift.parts import CameraFit, Geometry, Texture
from animallift.photo.box_marks import box_label, coat_class_of_crop, draw_box
from animallift.recognize.recognition import Recognition
from animallift.stages._model import Encoding


@dataclass(frozen=True)
class UsdParams:
    format: Literal["usdc", "usda", "usdz"] = param("usdc", "layer format (usdz packs the texture inside)")
    up_axis: Literal["Y", "Z"] = param("Y", "up axis of the layer (canonical Z-up is converted)")
    name: str = param("animal", "file stem of the asset: a plain name (no '/', not '..', no .usdc suffix)",
                      filename=True)
    preview: bool = param(True, "render preview.png (input photo + 6 turntable views)")
    preview_res: int = param(192, "pixels per preview view (at most 1024: 4096 took > 300 s)", ge=16, le=1024)
    clips: tuple[str, ...] = param((), "motion clips to add as SkelAnimations (walk, trot, gallop, idle, sit_down, "
                                       "lie_down; the first is bound); see `pipeline animate --clip list`")


def _preview(encode: Encoding, recognize: Recognition, vertices, template, texture: np.ndarray, strands, res: int,
             fit=None) -> np.ndarray:
    """uint8 [2·res, 5·res, 3]: the input crop with the animal-mask outline and the body posed and seen as the
    photo_fit stage fitted it (``fit``: (posed vertices, its arrays)) (left, 2x2 cells) beside 6 turntable
    views (3 x 2)."""
    import torch

    from animallift.synth.render.render import render_turntable
    from animallift.synth.render.scene import Strands as RenderStrands

    tex = texture.astype(np.float32) / 255.0
    rs = None
    if strands is not None and len(strands):
        from animallift.fur.root_color import root_colors  # the same coat colour as USD displayColor

        rs = RenderStrands(points=strands.points, colors=root_colors(tex, strands.root_uv), widths=strands.widths)
    views = render_turntable(vertices, template.faces, template.uv, template.uv_faces, tex, rs, res=res, ssaa=1)
    photo = _photo_panel(encode.image, encode.crop_box, recognize, 2 * res, fit, template.faces)
    grid = np.concatenate([np.concatenate(views[:3], 1), np.concatenate(views[3:], 1)], 0)
    sheet = np.clip(np.rint(np.concatenate([photo, grid], 1) * 255.0), 0, 255).astype(np.uint8)
    return box_label(sheet, recognize.animal_box, recognize.mask.shape[1::-1])


def _photo_panel(photo_chw: np.ndarray, crop_box, recognize: Recognition, size: int, fit=None, faces=None
                 ) -> np.ndarray:
    """float [size,size,3]: the model's input crop (``crop_box`` of the photo) with the fitted body drawn over it
    (``fit``: (posed vertices, the photo_fit stage's CameraFit)) and the recognizer's animal-mask outline in
    yellow."""
    import torch
    from scipy import ndimage

    from animallift.preprocess import crop_square

    img = torch.nn.functional.interpolate(torch.from_numpy(photo_chw)[None], size=(size, size), mode="bilinear",
                                          antialias=True)[0].permute(1, 2, 0).numpy().copy()
    if fit is not None:
        from animallift.fit.overlay import draw_fit

        world, camera = fit
        x0, y0, x1, _ = (float(v) for v in crop_box)
        img = draw_fit(img, world, faces, camera.K, camera.canonical_to_camera, offset=(x0, y0),
                       scale=size / (x1 - x0))
    mask = np.asarray(recognize.mask, np.float32) / 255.0
    if mask.max() > 0:
        m = crop_square(np.repeat(mask[..., None], 3, axis=2), crop_box, size, fill=0.0)[0] > 0.5
        edge = m & ~ndimage.binary_erosion(m, iterations=max(1, size // 160))
        img[edge] = (1.0, 0.85, 0.1)
    return draw_box(img, crop_box, recognize.animal_box)  # the box used, in cyan


def usd_export(p: UsdParams, *, recognize: Recognition, encode: Encoding, geometry: Geometry, texture: Texture,
               strand_rebuild: SkinnedStrands, photo_fit: CameraFit, ctx) -> DirectoryArtifact:
    from animallift.atomic import atomic_write_json
    from animallift.canon.template import load_template
    from animallift.fit.overlay import posed_vertices
    from animallift.fit.report import fit_warning, photo_fit_summary
    from animallift.imaging import write_png
    from animallift.recognize.recognition import add_warnings
    from animallift.usd.animal import AnimalAsset, photo_clip

    t = load_template()
    strands = strand_rebuild.strands
    info = recognize.summary()
    fit = photo_fit_summary(photo_fit, p.up_axis)
    info = add_warnings(info, [fit_warning(fit["iou"])])
    usd_info = {**{k: v for k, v in info.items() if k != "warnings"},  # customData: no lists ("warning" has them)
                "breeds": {b["breed"]: b["probability"] for b in info["breeds"]}}
    animal = AnimalAsset.from_prediction(t, geometry=geometry, texture=texture, strands=strand_rebuild,
                                         custom_data=usd_info, up_axis=p.up_axis)
    # the photo's pose goes last: a clip the user asked for stays the bound one
    clips = (*p.clips, photo_clip(photo_fit.pose, photo_fit.trans))
    asset = animal.write(ctx.scratch / f"{p.name}.{p.format}", clips=clips)
    outputs = {"usd": asset.path.relative_to(ctx.scratch).as_posix()}
    if (coat := coat_class_of_crop(encode.image, encode.crop_box, recognize.mask)) is not None:
        info["coat_class"] = coat  # asset.json only: the devset's coat classes, for `pipeline run`'s batch table
    if info:
        atomic_write_json(ctx.scratch / "asset.json", {**info, "photo_fit": fit})
        outputs["metadata"] = "asset.json"
    if asset.texture is not None:
        outputs["texture"] = asset.texture.relative_to(ctx.scratch).as_posix()
    if p.preview:
        world = posed_vertices(t, geometry.vertices, geometry.joints, photo_fit.pose, photo_fit.trans)
        sheet = _preview(encode, recognize, geometry.vertices, t, texture.rgb, strands, p.preview_res,
                         fit=(world, photo_fit))
        write_png(ctx.scratch / "preview.png", sheet)
        outputs["preview"] = "preview.png"
    return DirectoryArtifact(ctx.scratch, outputs)


DECLARATION = declare(stage="usd_export", implementation="usd_skel_export", version="4", fn=usd_export)
