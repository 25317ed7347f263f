"""Runs INSIDE the Blender venv (bpy): open a .blend written by `pipeline blend` and say how it shows colours.

Usage: .venv-blender/bin/python tests/usd/blend_colour_check.py FILE.blend OUT_DIR
Writes OUT_DIR/colour.json (the scene's view transform, look, exposure, gamma, display device; every image
texture's colour space) and OUT_DIR/shown.png: the body's albedo saved through the scene's colour management
(``Image.save_render``), i.e. the colours Blender puts on the screen for those texels.
"""
import json
import os
import sys

import bpy


def main(path, out_dir):
    bpy.ops.wm.open_mainfile(filepath=path)
    scene = bpy.context.scene
    v = scene.view_settings
    nodes = [n for m in bpy.data.materials if m.node_tree for n in m.node_tree.nodes
             if n.type == "TEX_IMAGE" and n.image is not None]
    rep = {"view_transform": v.view_transform, "look": v.look, "exposure": v.exposure, "gamma": v.gamma,
           "display_device": scene.display_settings.display_device,
           "textures": {n.image.name: n.image.colorspace_settings.name for n in nodes}}
    scene.render.image_settings.file_format = "PNG"
    scene.render.image_settings.color_mode = "RGB"
    nodes[0].image.save_render(os.path.join(out_dir, "shown.png"), scene=scene)
    with open(os.path.join(out_dir, "colour.json"), "w") as f:
        json.dump(rep, f)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
