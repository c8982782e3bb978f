# Blender 3.4's Cycles on the CPU rendering a frame that finray exported
# (`finray export --obj`), with finray's camera and lights: the peer for
# time-to-noise (bench/noise_vs_time).
#
#   blender -b --factory-startup --python bench/cycles_render.py -- SPEC.json OUT.exr SPP FRAME.obj [SEED] [SETTINGS]
#
# SETTINGS is "matched" (the default) or "defaults". Matched renders what
# finray renders: its pixel filter (a Gaussian of standard deviation 0.5
# pixel; Cycles' Gaussian of width w has sigma w / 4) and an unbiased
# estimate, with Cycles' clamps and its glossy blur (Filter Glossy) off.
# Defaults keeps Cycles' own: the 1.5-pixel Blackman-Harris filter, indirect
# light clamped at 10 and glossy blur 1, which trade bias for less noise.
#
# SPEC.json is `finray bench render --json` output (size, depth, threads,
# camera, sun, ambient). finray's world has +y up; the OBJ importer turns it
# into Blender's +z up, (x, y, z) -> (x, -z, y), and so is every direction
# here. The sky is the uniform ambient radiance; the sun a sun lamp of the
# same irradiance and angular size. Prints "FINRAY_PEER {json}" with the
# wall time of the render.
import json
import math
import sys
import time

import bpy
from mathutils import Vector

args = sys.argv[sys.argv.index("--") + 1:]
spec, out_path, spp = json.load(open(args[0])), args[1], int(args[2])
obj_path = args[3]
seed = int(args[4]) if len(args) > 4 else 1
settings = args[5] if len(args) > 5 else "matched"
if settings not in ("matched", "defaults"):
    sys.exit("settings must be matched or defaults, not " + settings)


def to_blender(v):
    return Vector((v[0], -v[2], v[1]))


bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.wm.obj_import(filepath=obj_path, forward_axis="NEGATIVE_Z", up_axis="Y")
scene = bpy.context.scene
scene.render.engine = "CYCLES"
scene.cycles.device = "CPU"
scene.cycles.samples = spp
scene.cycles.use_adaptive_sampling = False
scene.cycles.use_denoising = False
scene.cycles.max_bounces = spec["max_depth"]
for kind in ("diffuse", "glossy", "transmission", "volume", "transparent_max"):
    setattr(scene.cycles, kind + ("" if kind == "transparent_max" else "_bounces"), spec["max_depth"])
scene.cycles.seed = seed
if settings == "matched":
    scene.cycles.pixel_filter_type = "GAUSSIAN"
    scene.cycles.filter_width = 2.0
    scene.cycles.sample_clamp_direct = 0
    scene.cycles.sample_clamp_indirect = 0
    scene.cycles.blur_glossy = 0
scene.render.threads_mode = "FIXED"
scene.render.threads = spec["threads"]
scene.render.resolution_x, scene.render.resolution_y = spec["width"], spec["height"]
scene.render.resolution_percentage = 100
scene.render.image_settings.file_format = "OPEN_EXR"
scene.render.image_settings.color_depth = "32"
scene.view_settings.view_transform = "Standard"

cam_data = bpy.data.cameras.new("camera")
cam_data.sensor_fit = "VERTICAL"
cam_data.angle_y = math.radians(spec["camera"]["fov"])
cam = bpy.data.objects.new("camera", cam_data)
scene.collection.objects.link(cam)
position, lookat = to_blender(spec["camera"]["position"]), to_blender(spec["camera"]["lookat"])
cam.location = position
cam.rotation_euler = (lookat - position).to_track_quat("-Z", "Y").to_euler()
scene.camera = cam

sun = spec["sun"]
irradiance = sun["irradiance"]
strength = max(irradiance)
light_data = bpy.data.lights.new("sun", "SUN")
light_data.energy = strength
light_data.color = [c / strength for c in irradiance] if strength > 0 else (1, 1, 1)
light_data.angle = math.radians(sun.get("angular_diameter", 0.53))
light = bpy.data.objects.new("sun", light_data)
scene.collection.objects.link(light)
light.rotation_euler = (-to_blender(sun["direction"])).to_track_quat("-Z", "Y").to_euler()

world = bpy.data.worlds.new("world")
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Color"].default_value = (*spec["ambient"], 1)
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 1
scene.world = world

scene.render.filepath = out_path
start = time.time()
bpy.ops.render.render(write_still=True)
seconds = time.time() - start
print("FINRAY_PEER " + json.dumps({"peer": "blender %s cycles cpu" % bpy.app.version_string, "spp": spp,
                                   "seconds": seconds, "threads": spec["threads"]}))
