# Run by tests/blender/blender_roundtrip_test.cpp inside Blender 3.4 (headless):
#   blender -b --factory-startup --python blender_check.py -- import FILE.glb REFERENCE.json
#   blender -b --factory-startup --python blender_check.py -- fbx IN.glb OUT.fbx
# "import" opens a GLB as an artist would and prints one line "A3SYN_RESULT {json}" with what
# Blender shows: the active action, every armature's bones, each mesh object's parent, and the
# distance between Blender's evaluated (skinned) vertices and a3syn's own skinning.
# "fbx" imports a GLB and exports it as FBX with Blender's defaults (centimetres).
import json
import sys

import bpy
import numpy

numpy.bool = bool  # Debian's NumPy 1.24 dropped the alias Blender 3.4's glTF importer uses


def gltf_coords(obj, mesh):
    """World-space vertices of an evaluated mesh in glTF's frame (Y up): (x, z, -y)."""
    m = obj.matrix_world
    out = numpy.empty((len(mesh.vertices), 3))
    for i, v in enumerate(mesh.vertices):
        w = m @ v.co
        out[i] = (w.x, w.z, -w.y)
    return out


def nearest(a, b):
    """Largest distance from a point of a to its nearest point of b (chunked)."""
    worst = 0.0
    for i in range(0, len(a), 512):
        d = ((a[i:i + 512, None, :] - b[None, :, :]) ** 2).sum(-1)
        worst = max(worst, float(numpy.sqrt(d.min(1)).max()))
    return worst


def check_import(path, reference):
    ref = json.load(open(reference))
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=path)
    scene = bpy.context.scene
    scene.frame_set(scene.frame_current)
    deps = bpy.context.evaluated_depsgraph_get()
    armatures = [o for o in scene.objects if o.type == 'ARMATURE']
    result = {"armatures": [], "meshes": [], "frame": scene.frame_current}
    for a in armatures:
        action = a.animation_data.action if a.animation_data else None
        result["armatures"].append({"name": a.name,
                                    "action": action.name if action else None,
                                    "bones": [b.name for b in a.data.bones]})
    rig = []
    for o in scene.objects:
        if o.type != 'MESH':
            continue
        skinned = any(m.type == 'ARMATURE' for m in o.modifiers)
        top = o
        while top.parent is not None:
            top = top.parent
        result["meshes"].append({"name": o.name, "parent": o.parent.name if o.parent else None,
                                 "parent_type": o.parent.type if o.parent else None,
                                 "root": top.name, "root_type": top.type,
                                 "under_armature": any(top == a or o.parent == a
                                                       for a in armatures),
                                 "skinned": skinned})
        if o.name in ref.get("not_rig", []):
            continue
        ev = o.evaluated_get(deps)
        mesh = ev.to_mesh()
        rig.append(gltf_coords(o, mesh))
        ev.to_mesh_clear()
    got = numpy.concatenate(rig) if rig else numpy.zeros((0, 3))
    want = numpy.array(ref["vertices"], dtype=float).reshape(-1, 3)
    result["vertex_count"] = int(len(got))
    result["reference_count"] = int(len(want))
    if len(got) and len(want):
        result["distance_to_reference"] = nearest(got, want)
        result["distance_from_reference"] = nearest(want, got)
    print("A3SYN_RESULT " + json.dumps(result))


def export_fbx(src, dst):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=src)
    # Blender's defaults (unit scale applied: the file is in centimetres), without baking the
    # clips (not needed for a pose and the slowest part).
    bpy.ops.export_scene.fbx(filepath=dst, bake_anim=False)
    print("A3SYN_RESULT " + json.dumps({"exported": dst}))


args = sys.argv[sys.argv.index("--") + 1:]
if args[0] == "import":
    check_import(args[1], args[2])
elif args[0] == "fbx":
    export_fbx(args[1], args[2])
else:
    raise SystemExit("unknown mode " + args[0])
