"""Runs INSIDE Blender's Python (bpy), never imported by the project: build the .blend for ``pipeline blend``.

Usage: BLENDER_PYTHON _bpy_build.py JOB.json   (JOB written by animallift.usd.blend.build_blend)

Steps: import the USD (armature, skinned body, textured material, hair curves) → bind the hair to the body
(surface, UV map ``st``, ``rest_position``) with a Geometry Nodes modifier: Deform Curves on Surface on the
guides + Interpolate Curves children at the job's child root UVs (sampled on the deformed body) → a Principled
Hair BSDF coloured by the guides' ``displayColor`` → one Action per clip, keyed from UsdSkel's skeleton-space
joint transforms → colour management that shows the albedo as painted (:func:`show_colours_as_painted`) →
optional Cycles CPU render → save atomically. A JSON report says what was built.
"""
import json
import os
import sys
import time

import bpy
import numpy as np
from mathutils import Matrix


def _objects():
    by = {}
    for ob in bpy.data.objects:
        by.setdefault(ob.type, []).append(ob)
    return by


def _socket(sockets, *names):
    for n in names:
        if n in sockets:
            return sockets[n]
    raise KeyError(f"none of {names} in {[s.name for s in sockets]}")


def _node(nodes, kind, **props):
    n = nodes.new(kind)
    for k, v in props.items():
        setattr(n, k, v)
    return n


def _child_roots_object(child_uv):
    me = bpy.data.meshes.new("FurChildRoots")
    me.vertices.add(len(child_uv))
    attr = me.attributes.new("child_uv", "FLOAT2", "POINT")
    if len(child_uv):
        attr.data.foreach_set("vector", np.ascontiguousarray(child_uv, np.float32).ravel())
    ob = bpy.data.objects.new("FurChildRoots", me)
    bpy.context.scene.collection.objects.link(ob)
    ob.hide_render = True
    ob.hide_set(True)
    return ob


def _sample_on_body(nodes, links, body_geo, value_socket, uv_name, data_type="FLOAT_VECTOR"):
    """Sample UV Surface of the (deformed) body at the UV in attribute ``uv_name`` of the calling geometry."""
    st = _node(nodes, "GeometryNodeInputNamedAttribute", data_type="FLOAT_VECTOR")
    st.inputs["Name"].default_value = "st"
    uv = _node(nodes, "GeometryNodeInputNamedAttribute", data_type="FLOAT_VECTOR")
    uv.inputs["Name"].default_value = uv_name
    s = _node(nodes, "GeometryNodeSampleUVSurface", data_type=data_type)
    links.new(body_geo, _socket(s.inputs, "Mesh"))
    links.new(value_socket, _socket(s.inputs, "Value"))
    links.new(st.outputs["Attribute"], _socket(s.inputs, "Source UV Map", "UV Map"))
    links.new(uv.outputs["Attribute"], _socket(s.inputs, "Sample UV"))
    return s


def fur_node_group(body, child_obj, with_children, width_scale=1.0):
    ng = bpy.data.node_groups.new("AnimalLift Fur", "GeometryNodeTree")
    ng.interface.new_socket(name="Geometry", in_out="INPUT", socket_type="NodeSocketGeometry")
    ng.interface.new_socket(name="Geometry", in_out="OUTPUT", socket_type="NodeSocketGeometry")
    nodes, links = ng.nodes, ng.links
    gin, gout = nodes.new("NodeGroupInput"), nodes.new("NodeGroupOutput")
    deform = nodes.new("GeometryNodeDeformCurvesOnSurface")
    links.new(gin.outputs[0], _socket(deform.inputs, "Curves"))
    guides = _socket(deform.outputs, "Curves")
    if not with_children:
        links.new(guides, gout.inputs[0])
        return ng
    body_info = _node(nodes, "GeometryNodeObjectInfo", transform_space="RELATIVE")
    body_info.inputs["Object"].default_value = body
    body_geo = _socket(body_info.outputs, "Geometry")
    kids_info = _node(nodes, "GeometryNodeObjectInfo", transform_space="ORIGINAL")
    kids_info.inputs["Object"].default_value = child_obj
    to_points = nodes.new("GeometryNodeMeshToPoints")
    links.new(_socket(kids_info.outputs, "Geometry"), _socket(to_points.inputs, "Mesh"))
    pos = nodes.new("GeometryNodeInputPosition")
    normal = nodes.new("GeometryNodeInputNormal")
    at_pos = _sample_on_body(nodes, links, body_geo, pos.outputs[0], "child_uv")
    at_normal = _sample_on_body(nodes, links, body_geo, normal.outputs[0], "child_uv")
    set_pos = nodes.new("GeometryNodeSetPosition")
    links.new(_socket(to_points.outputs, "Points"), _socket(set_pos.inputs, "Geometry"))
    links.new(_socket(at_pos.outputs, "Value"), _socket(set_pos.inputs, "Position"))
    guide_normal = _sample_on_body(nodes, links, body_geo, normal.outputs[0], "surface_uv_coordinate")
    interp = nodes.new("GeometryNodeInterpolateCurves")
    links.new(guides, _socket(interp.inputs, "Guide Curves"))
    links.new(_socket(guide_normal.outputs, "Value"), _socket(interp.inputs, "Guide Up"))
    links.new(_socket(set_pos.outputs, "Geometry"), _socket(interp.inputs, "Points"))
    links.new(_socket(at_normal.outputs, "Value"), _socket(interp.inputs, "Point Up"))
    kids = _socket(interp.outputs, "Curves")
    if width_scale != 1.0:  # children thinned below the asset's child_count: widened by what was thinned
        radius = nodes.new("GeometryNodeInputRadius")
        mul = _node(nodes, "ShaderNodeMath", operation="MULTIPLY")
        links.new(radius.outputs[0], mul.inputs[0])
        mul.inputs[1].default_value = float(width_scale)
        set_r = nodes.new("GeometryNodeSetCurveRadius")
        links.new(kids, _socket(set_r.inputs, "Curve", "Curves"))
        links.new(mul.outputs[0], _socket(set_r.inputs, "Radius"))
        kids = _socket(set_r.outputs, "Curve", "Curves")
    join = nodes.new("GeometryNodeJoinGeometry")
    links.new(guides, join.inputs[0])
    links.new(kids, join.inputs[0])
    links.new(join.outputs[0], gout.inputs[0])
    return ng


def hair_material():
    mat = bpy.data.materials.new("FurMat")
    try:
        mat.use_nodes = True
    except Exception:  # Blender versions where materials always use nodes
        pass
    nt = mat.node_tree
    for n in list(nt.nodes):
        if n.type != "OUTPUT_MATERIAL":
            nt.nodes.remove(n)
    out = next(n for n in nt.nodes if n.type == "OUTPUT_MATERIAL")
    hair = nt.nodes.new("ShaderNodeBsdfHairPrincipled")
    hair.parametrization = "COLOR"
    attr = nt.nodes.new("ShaderNodeAttribute")
    attr.attribute_name = "displayColor"
    nt.links.new(attr.outputs["Color"], hair.inputs["Color"])
    nt.links.new(hair.outputs[0], out.inputs["Surface"])
    return mat


def _usd_matrix(rows):
    """USD row-vector 4x4 (translation in the last row) → mathutils column-vector Matrix."""
    return Matrix([list(r) for r in np.asarray(rows, np.float64).T])


def key_actions(arm, clips, arrays, names, parents):
    """One Action per clip; pose bone matrix_basis from UsdSkel's skeleton-space joint transforms S_j:
    posed armature-space bone matrix P_j = S_j · Bind_j⁻¹ · Rest_j, converted to bone-local space with
    Bone.convert_local_to_pose (parent's posed/rest matrices given explicitly, so no depsgraph updates)."""
    bind_inv = [_usd_matrix(m).inverted() for m in arrays["bind"]]
    bones = [arm.data.bones[n] for n in names]
    pbones = [arm.pose.bones[n] for n in names]
    for pb in pbones:
        pb.rotation_mode = "QUATERNION"
    arm.animation_data_create()
    actions = []
    for ci, clip in enumerate(clips):
        skel = arrays[f"clip{ci}"]
        act = bpy.data.actions.new(clip["name"])
        act.use_fake_user = True
        arm.animation_data.action = act
        for t in range(clip["frames"]):
            posed = [_usd_matrix(skel[t, j]) @ bind_inv[j] @ bones[j].matrix_local for j in range(len(names))]
            for j, (bone, pb) in enumerate(zip(bones, pbones)):
                p = parents[j]
                if p < 0:
                    basis = bone.convert_local_to_pose(posed[j], bone.matrix_local, invert=True)
                else:
                    basis = bone.convert_local_to_pose(posed[j], bone.matrix_local, parent_matrix=posed[p],
                                                       parent_matrix_local=bones[p].matrix_local, invert=True)
                pb.matrix_basis = basis
                pb.keyframe_insert("location", frame=1 + t, group=pb.name)
                pb.keyframe_insert("rotation_quaternion", frame=1 + t, group=pb.name)
        actions.append(act)
    return actions


def _body_at(body, frame):
    scene = bpy.context.scene
    scene.frame_set(frame)
    dg = bpy.context.evaluated_depsgraph_get()
    ev = body.evaluated_get(dg)
    me = ev.to_mesh()
    co = np.empty(len(me.vertices) * 3)
    me.vertices.foreach_get("co", co)
    ev.to_mesh_clear()
    return co.reshape(-1, 3)


def show_colours_as_painted(scene):
    """View transform "Standard", no look, exposure 0, gamma 1 on an sRGB display: the identity from the sRGB
    albedo to the screen, as in our preview.png. Blender's default (AgX since 4.0, Filmic before) is a tone curve
    for HDR renders; it shows an sRGB texture darker and greyer (the lying lion's texture, median sRGB 226,163,119,
    appears as 189,153,127: ΔE00 8.2 per texel), so the coat a user sees would be neither the photo's nor ours.
    Returns the texture images' colour spaces ({image: name}; the USD's ``sourceColorSpace`` sRGB reads as
    "sRGB")."""
    scene.display_settings.display_device = "sRGB"
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    return {img.name: img.colorspace_settings.name for img in bpy.data.images if img.source == "FILE"}


def render(path, frame, res, samples, body, fur):
    """Render ``frame`` with a temporary camera, sun, ground plane and world colour; all of them are removed
    again afterwards (the saved .blend holds the asset only, no render scaffolding)."""
    scene = bpy.context.scene
    before = {"objects": set(bpy.data.objects), "meshes": set(bpy.data.meshes), "cameras": set(bpy.data.cameras),
              "lights": set(bpy.data.lights), "worlds": set(bpy.data.worlds), "materials": set(bpy.data.materials)}
    old_world, old_camera = scene.world, scene.camera
    try:
        return _render(path, frame, res, samples, body, fur)
    finally:
        scene.camera = old_camera
        scene.world = old_world
        for kind in ("objects", "meshes", "cameras", "lights", "worlds", "materials"):
            coll = getattr(bpy.data, kind)
            for block in [b for b in coll if b not in before[kind]]:
                coll.remove(block)


def _render(path, frame, res, samples, body, fur):
    scene = bpy.context.scene
    scene.frame_set(frame)
    dg = bpy.context.evaluated_depsgraph_get()
    co = _body_at(body, frame)
    mw = np.array(body.matrix_world)
    world = co @ mw[:3, :3].T + mw[:3, 3]
    lo, hi = world.min(0), world.max(0)
    centre, size = 0.5 * (lo + hi), float(np.linalg.norm(hi - lo))
    from mathutils import Vector
    cam_data = bpy.data.cameras.new("Camera")
    cam_data.lens = 50
    cam = bpy.data.objects.new("Camera", cam_data)
    scene.collection.objects.link(cam)
    cam.location = Vector(centre) + Vector((0.55, -1.25, 0.45)) * size
    cam.rotation_euler = (Vector(centre) - cam.location).to_track_quat("-Z", "Y").to_euler()
    scene.camera = cam
    sun_data = bpy.data.lights.new("Sun", "SUN")
    # lit white ≈ 1: the view transform is Standard (show_colours_as_painted), which clips what AgX would compress
    sun_data.energy = 2.0
    sun = bpy.data.objects.new("Sun", sun_data)
    sun.rotation_euler = (0.7, 0.2, 0.9)
    scene.collection.objects.link(sun)
    if scene.world is None:
        scene.world = bpy.data.worlds.new("World")
    try:
        scene.world.use_nodes = True
    except Exception:
        pass
    bg = next((n for n in scene.world.node_tree.nodes if n.type == "BACKGROUND"), None)
    if bg is not None:
        bg.inputs["Color"].default_value = (0.55, 0.6, 0.65, 1.0)
        bg.inputs["Strength"].default_value = 0.5
    # a ground plane at the paws
    bpy.ops.mesh.primitive_plane_add(size=size * 4, location=(centre[0], centre[1], float(lo[2])))
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.cycles.use_denoising = False
    scene.render.resolution_x, scene.render.resolution_y = res
    scene.render.resolution_percentage = 100
    scene.render.image_settings.file_format = "PNG"
    scene.render.filepath = path
    scene.render.threads_mode = "FIXED"
    scene.render.threads = 2
    t0 = time.time()
    bpy.ops.render.render(write_still=True)
    return time.time() - t0


def main(job_path):
    job = json.loads(open(job_path).read())
    arrays = dict(np.load(job["arrays"]))
    t0 = time.time()
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.wm.usd_import(filepath=job["usd"])
    by = _objects()
    arm, body = by["ARMATURE"][0], by["MESH"][0]
    fur = by.get("CURVES", [None])[0]
    report = {"objects": sorted(ob.name for ob in bpy.data.objects), "clips": [c["name"] for c in job["clips"]]}
    importer_action = arm.animation_data.action if arm.animation_data else None
    if importer_action is not None:
        importer_action.name = "_usd_import"      # our actions take the clip names

    body.add_rest_position_attribute = True
    if fur is not None:
        fur.data.surface = body
        fur.data.surface_uv_map = "st"
        child_uv = arrays["child_uv"]
        child_obj = _child_roots_object(child_uv) if len(child_uv) else None
        mod = fur.modifiers.new("AnimalLift Fur", "NODES")
        scale = float(job.get("child_width_scale", 1.0))
        mod.node_group = fur_node_group(body, child_obj, child_obj is not None, scale)
        fur.data.materials.clear()
        fur.data.materials.append(hair_material())
        report["guides"] = len(fur.data.curves)
        report["children"] = int(len(child_uv))
        report["child_width_scale"] = scale

    actions = key_actions(arm, job["clips"], arrays, job["joint_names"], job["parents"]) if job["clips"] else []
    scene = bpy.context.scene
    if actions:
        first = job["clips"][0]
        mid = 1 + first["frames"] // 2
        # cross-check our first action against the action Blender's USD importer built from the same clip
        if importer_action is not None:
            arm.animation_data.action = importer_action
            ref = _body_at(body, mid)
            arm.animation_data.action = actions[0]
            ours = _body_at(body, mid)
            report["importer_action_max_diff"] = float(np.abs(ours - ref).max())
            bpy.data.actions.remove(importer_action)
        arm.animation_data.action = actions[0]
        scene.frame_start, scene.frame_end = 1, first["frames"]
        scene.render.fps = int(round(first["fps"]))
        report["actions"] = [a.name for a in actions]
    report["texture_colorspaces"] = show_colours_as_painted(scene)
    report["view_transform"] = scene.view_settings.view_transform
    if job.get("render"):
        frame = job["render_frame"] or (1 + job["clips"][0]["frames"] // 2 if job["clips"] else 1)
        report["render_seconds"] = render(job["render"], frame, tuple(job["render_res"]), job["render_samples"],
                                          body, fur)
        report["render_frame"] = frame
    scene.frame_set(1)
    # pack the textures into the .blend: a copied or mailed file keeps its coat (the USD's path is relative)
    bpy.ops.file.pack_all()
    report["packed_images"] = sorted(img.name for img in bpy.data.images if img.packed_file is not None)
    report["unpacked_images"] = sorted(img.name for img in bpy.data.images
                                       if img.packed_file is None and img.source == "FILE")
    report["saved_objects"] = sorted(ob.name for ob in bpy.data.objects)
    out = job["out"]
    tmp = os.path.join(os.path.dirname(out), f".{os.path.basename(out)}.tmp.blend")
    bpy.ops.wm.save_as_mainfile(filepath=tmp, compress=True)
    os.replace(tmp, out)
    report["seconds"] = time.time() - t0
    with open(job["report"], "w") as f:
        json.dump(report, f)


if __name__ == "__main__":
    main(sys.argv[1])
