# Blender's own glTF importer on a file finray exported (ctest gltf.blender_import):
#   blender --background --factory-startup --python tests/fish/blender_import.py -- FILE KEYS
# Passes when it imports one mesh with KEYS shape keys (plus the basis) and an
# action that drives them; exits 1 otherwise.
import sys

import bpy
import numpy

# Debian 12 pairs Blender 3.4 with numpy 1.24, which dropped the np.bool alias
# that Blender 3.4's glTF importer still uses.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

args = sys.argv[sys.argv.index("--") + 1:]
path, keys = args[0], int(args[1])
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=path)
meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
ok = len(meshes) == 1
blocks = meshes[0].data.shape_keys.key_blocks if ok and meshes[0].data.shape_keys else []
ok = ok and len(blocks) == keys + 1 and len(bpy.data.actions) == 1 and len(meshes[0].data.materials) > 0
print("blender_import: %s: %d meshes, %d shape keys, %d actions, %d materials: %s"
      % (path, len(meshes), len(blocks), len(bpy.data.actions), len(meshes[0].data.materials) if meshes else 0,
         "ok" if ok else "FAILED"))
sys.exit(0 if ok else 1)
