# Imports an exported glTF into Blender (a real client, run headless) and prints what it
# made of it, one JSON line: meshes, their polygons, shape keys, colour attributes,
# materials and actions. Usage: blender -b --factory-startup --python THIS -- FILE
import json
import sys

import bpy
import numpy

# Debian 12's Blender 3.4 glTF importer still says numpy.bool, which numpy 1.24 removed.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=sys.argv[-1])
meshes = [o for o in bpy.data.objects if o.type == "MESH"]
print("FAPKIT " + json.dumps({
    "meshes": len(meshes),
    "polygons": sum(len(o.data.polygons) for o in meshes),
    "shape_keys": sum(len(o.data.shape_keys.key_blocks) if o.data.shape_keys else 0 for o in meshes),
    "colour_attributes": sum(len(o.data.color_attributes) for o in meshes),
    "materials": sum(len(o.data.materials) for o in meshes),
    "actions": len(bpy.data.actions),
}))
