"""Runs INSIDE the Blender venv (bpy), never in the project venv: import a USD asset and report what Blender made.

Usage: .venv-blender/bin/python tests/usd/blender_check.py ASSET.usd OUT.json [FRAME ...]
Writes a JSON report: objects by type, armature bones, the body's modifiers, material/texture nodes, the hair
curves' attributes, and the body's evaluated world-space vertices at each FRAME (Blender's Z-up world).
"""
import json
import os
import sys

import bpy


def main(asset, out, frames):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    result = bpy.ops.wm.usd_import(filepath=asset)
    report = {"import": sorted(result), "objects": []}
    scene = bpy.context.scene
    for ob in bpy.data.objects:
        report["objects"].append({"name": ob.name, "type": ob.type,
                                  "parent": ob.parent.name if ob.parent else None})
    arms = [ob for ob in bpy.data.objects if ob.type == "ARMATURE"]
    meshes = [ob for ob in bpy.data.objects if ob.type == "MESH"]
    hair = [ob for ob in bpy.data.objects if ob.type == "CURVES"]
    if arms:
        report["bones"] = [[b.name, b.parent.name if b.parent else None] for b in arms[0].data.bones]
        report["armature"] = arms[0].name
        report["action"] = arms[0].animation_data.action.name if arms[0].animation_data and arms[0].animation_data.action else None
    if meshes:
        body = meshes[0]
        report["body"] = {
            "name": body.name, "vertices": len(body.data.vertices),
            "modifiers": [[m.type, getattr(m, "object", None) and m.object.name] for m in body.modifiers],
            "vertex_groups": len(body.vertex_groups), "uv_layers": [uv.name for uv in body.data.uv_layers],
            "materials": [m.name for m in body.data.materials if m]}
        nodes = []
        for mat in body.data.materials:
            if mat and mat.use_nodes:
                for node in mat.node_tree.nodes:
                    entry = {"type": node.type}
                    if node.type == "TEX_IMAGE" and node.image:
                        path = bpy.path.abspath(node.image.filepath)
                        entry.update(image=node.image.name, path=path, exists=os.path.isfile(path) or node.image.packed_file is not None,
                                     colorspace=node.image.colorspace_settings.name, size=list(node.image.size),
                                     linked=any(link.from_node == node for link in mat.node_tree.links))
                    nodes.append(entry)
        report["body"]["material_nodes"] = nodes
        report["body"]["frames"] = {}
        for f in frames:
            scene.frame_set(f)
            deps = bpy.context.evaluated_depsgraph_get()
            ev = body.evaluated_get(deps)
            mesh = ev.to_mesh()
            mw = ev.matrix_world
            report["body"]["frames"][str(f)] = [list(mw @ v.co) for v in mesh.vertices]
            ev.to_mesh_clear()
    if hair:
        curves = hair[0].data
        report["hair"] = {"name": hair[0].name, "curves": len(curves.curves), "points": len(curves.points),
                          "attributes": {a.name: [a.domain, a.data_type] for a in curves.attributes},
                          "radius_range": [min(p.radius for p in curves.points), max(p.radius for p in curves.points)]}
        uv = curves.attributes.get("surface_uv_coordinate")
        if uv is not None:
            report["hair"]["root_uv_first"] = list(uv.data[0].vector)
    report["frame_range"] = [scene.frame_start, scene.frame_end]
    with open(out, "w") as fh:
        json.dump(report, fh)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], [int(f) for f in sys.argv[3:]])
