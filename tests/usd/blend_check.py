"""Runs INSIDE the Blender venv (bpy): open a .blend written by `pipeline blend` and measure whether the fur
follows the body at FRAME.

Usage: .venv-blender/bin/python tests/usd/blend_check.py FILE.blend OUT.json FRAME
Writes: actions, the hair's modifiers / surface / material, the body's max displacement from its rest mesh at
FRAME, and the distance of every evaluated hair root (guides and children) to the nearest point of the
evaluated (deformed) body surface (BVH), in metres (Blender world units).
"""
import json
import sys

import bpy
import numpy as np
from mathutils import Vector
from mathutils.bvhtree import BVHTree


def main(path, out, frame):
    bpy.ops.wm.open_mainfile(filepath=path)
    body = next(o for o in bpy.data.objects if o.type == "MESH" and o.name.startswith("Body"))
    fur = next(o for o in bpy.data.objects if o.type == "CURVES")
    arm = next(o for o in bpy.data.objects if o.type == "ARMATURE")
    scene = bpy.context.scene
    rep = {"actions": sorted(a.name for a in bpy.data.actions),
           "active_action": arm.animation_data.action.name if arm.animation_data and arm.animation_data.action else None,
           "frame_range": [scene.frame_start, scene.frame_end],
           "fur_modifiers": [[m.type, m.node_group.name if m.type == "NODES" else None] for m in fur.modifiers],
           "fur_nodes": sorted({n.bl_idname for m in fur.modifiers if m.type == "NODES" for n in m.node_group.nodes}),
           "surface": fur.data.surface.name if fur.data.surface else None, "surface_uv_map": fur.data.surface_uv_map,
           "rest_position": bool(body.add_rest_position_attribute),
           "materials": [m.name for m in fur.data.materials if m],
           "hair_shader": sorted({n.bl_idname for m in fur.data.materials if m for n in m.node_tree.nodes}),
           "guide_attributes": sorted(a.name for a in fur.data.attributes)}
    rest = np.empty(len(body.data.vertices) * 3)
    body.data.vertices.foreach_get("co", rest)
    scene.frame_set(frame)
    dg = bpy.context.evaluated_depsgraph_get()
    ev_body = body.evaluated_get(dg)
    me = ev_body.to_mesh()
    posed = np.empty(len(me.vertices) * 3)
    me.vertices.foreach_get("co", posed)
    ev_body.to_mesh_clear()
    rep["body_moved"] = float(np.abs(posed - rest).max())
    bvh = BVHTree.FromObject(body, dg)
    ev_fur = fur.evaluated_get(dg)
    curves = ev_fur.data
    n_pts = len(curves.points)
    pos = np.empty(n_pts * 3)
    curves.attributes["position"].data.foreach_get("vector", pos)
    pos = pos.reshape(-1, 3)
    offsets = np.array([c.first_point_index for c in curves.curves])
    to_body = body.matrix_world.inverted() @ fur.matrix_world
    dist = []
    for p in pos[offsets]:
        q = to_body @ Vector(p)
        dist.append((bvh.find_nearest(q)[0] - q).length)
    dist = np.array(dist)
    rep.update(curves=len(curves.curves), guides=len(fur.data.curves),
               root_distance_p50=float(np.percentile(dist, 50)), root_distance_p99=float(np.percentile(dist, 99)),
               root_distance_max=float(dist.max()),
               evaluated_attributes=sorted(a.name for a in curves.attributes))
    with open(out, "w") as f:
        json.dump(rep, f, indent=1)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], int(sys.argv[3]))
