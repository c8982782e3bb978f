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
# same irradiance and angular size. With "water" in SPEC.json, the water
# too, and the sky through its surface (see there). Prints "FINRAY_PEER
# {json}" with the wall time of the render.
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
# finray's max_depth counts scattering vertices; Cycles' bounces count those
# after the first (0 bounces is direct light alone).
bounces = max(0, spec["max_depth"] - 1)
scene.cycles.max_bounces = bounces
for kind in ("diffuse", "glossy", "transmission", "volume"):
    setattr(scene.cycles, kind + "_bounces", bounces)
scene.cycles.transparent_max_bounces = spec["max_depth"]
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
background = world.node_tree.nodes["Background"]
scene.world = world
water = spec.get("water")
if not water:
    background.inputs["Color"].default_value = (*spec["ambient"], 1)
    background.inputs["Strength"].default_value = 1
else:
    # finray's water (renderer/medium.h): homogeneous, absorbing and scattering
    # with a Henyey-Greenstein phase function, everywhere below a flat
    # surface. Here a box of it, its top the surface, reaching 200 m down and
    # aside (nothing comes back through that much water); with a volume alone,
    # its boundary is invisible. Cycles' absorption is density (1 - colour),
    # its scattering density x colour.
    depth = 200.0
    surface = water["surface"] if water["surface"] is not None else depth
    bpy.ops.mesh.primitive_cube_add(size=2, location=(0, 0, surface - depth), scale=(depth, depth, depth))
    box = bpy.context.active_object
    material = bpy.data.materials.new("water")
    material.use_nodes = True
    material.cycles.homogeneous_volume = True
    nodes, links = material.node_tree.nodes, material.node_tree.links
    nodes.clear()
    output = nodes.new("ShaderNodeOutputMaterial")
    absorb, scatter = nodes.new("ShaderNodeVolumeAbsorption"), nodes.new("ShaderNodeVolumeScatter")
    absorb.inputs["Color"].default_value = (*[1 - a for a in water["absorption"]], 1)
    absorb.inputs["Density"].default_value = 1
    s_max = max(water["scattering"])
    scatter.inputs["Color"].default_value = (*[c / s_max for c in water["scattering"]], 1)
    scatter.inputs["Density"].default_value = s_max
    scatter.inputs["Anisotropy"].default_value = water["anisotropy"]
    both = nodes.new("ShaderNodeAddShader")
    links.new(absorb.outputs[0], both.inputs[0])
    links.new(scatter.outputs[0], both.inputs[1])
    links.new(both.outputs[0], output.inputs["Volume"])
    box.data.materials.append(material)
    # The sky above a flat surface, seen from below (renderer/environment.cpp):
    # squeezed into Snell's window, its radiance times n^2 and the Fresnel
    # transmittance, black outside the window. It depends on the elevation
    # alone: a colour ramp over the direction's up component, 30 stops
    # packed toward the window's rim, scaled to its brightest.
    n = 1.333
    sky = spec["sky"]

    def fresnel(cos_i, eta_i, eta_t):
        sin_t = eta_i / eta_t * math.sqrt(max(0.0, 1 - cos_i * cos_i))
        if sin_t >= 1:
            return 1.0
        cos_t = math.sqrt(1 - sin_t * sin_t)
        rs = (eta_i * cos_i - eta_t * cos_t) / (eta_i * cos_i + eta_t * cos_t)
        rp = (eta_t * cos_i - eta_i * cos_t) / (eta_t * cos_i + eta_i * cos_t)
        return 0.5 * (rs * rs + rp * rp)

    def window(up):
        sin_air = n * math.sqrt(max(0.0, 1 - up * up))
        if up <= 0 or sin_air >= 1:
            return [0.0, 0.0, 0.0]
        y = math.sqrt(1 - sin_air * sin_air)
        c = [h + (z - d) * 0.5 * y + ((z + d) * 0.5 - h) * y * y
             for z, h, d in zip(sky["zenith"], sky["horizon"], sky["nadir"])]
        t = (1 - fresnel(y, 1.0, n)) * n * n
        return [max(0.0, v) * t for v in c]

    rim = math.sqrt(1 - 1 / (n * n))
    stops = [rim + (1 - rim) * (i / 29) ** 2 for i in range(30)]  # a ramp holds 32
    peak = max(max(window(u)) for u in stops)
    tree = world.node_tree
    coords, split = tree.nodes.new("ShaderNodeTexCoord"), tree.nodes.new("ShaderNodeSeparateXYZ")
    ramp = tree.nodes.new("ShaderNodeValToRGB")
    ramp.color_ramp.interpolation = "LINEAR"
    elements = ramp.color_ramp.elements
    elements[0].position, elements[0].color = 0.0, (0, 0, 0, 1)
    elements[1].position, elements[1].color = stops[0], (0, 0, 0, 1)
    for u in stops[1:]:
        e = elements.new(u)
        e.color = (*[v / peak if peak > 0 else 0 for v in window(u)], 1)
    tree.links.new(coords.outputs["Generated"], split.inputs[0])
    tree.links.new(split.outputs["Z"], ramp.inputs["Fac"])
    tree.links.new(ramp.outputs["Color"], background.inputs["Color"])
    background.inputs["Strength"].default_value = peak

scene.render.filepath = out_path
start = time.time()
bpy.ops.render.render(write_still=True)
seconds = time.time() - start
print("FINRAY_PEER " + json.dumps({"peer": "blender %s cycles cpu" % bpy.app.version_string, "spp": spp,
                                   "seconds": seconds, "threads": spec["threads"]}))
