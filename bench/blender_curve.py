# Blender's Curve modifier on the same mesh and the same swimming spine as
# `finray bench deform`, timed per frame: the peer for deform throughput.
#
#   blender -b --factory-startup --python bench/blender_curve.py -- MESH.ply REPEATS [--json]
#
# The mesh is finray's procedural tuna (written by `finray bench deform
# --write-mesh`), snout at x = -0.5, caudal tip at x = +0.5. The spine is a
# cubic NURBS with 5 control points from x = -0.52 to 0.5, as finray's body
# axis, moved each frame by the same body wave (tail amplitude 0.1 L). Only
# the depsgraph update that re-evaluates the modifier is timed.
import json
import math
import statistics
import sys
import time

import bpy

args = sys.argv[sys.argv.index("--") + 1:]
mesh_path, repeats, as_json = args[0], int(args[1]), "--json" in args

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_mesh.ply(filepath=mesh_path)
fish = bpy.context.selected_objects[0]

# Curve object space: x runs from the spine's start, as the Curve modifier expects.
start, end = -0.52, 0.5
curve = bpy.data.curves.new("spine", "CURVE")
curve.dimensions = "3D"
spline = curve.splines.new("NURBS")
spline.points.add(4)
spline.order_u = 4
spline.use_endpoint_u = True
greville = [0, 1 / 6, 0.5, 5 / 6, 1]  # collinear points at these parameters: a uniformly parametrised line
for p, g in zip(spline.points, greville):
    p.co = ((end - start) * g, 0, 0, 1)
spine = bpy.data.objects.new("spine", curve)
spine.location = (start, 0, 0)
bpy.context.scene.collection.objects.link(spine)
modifier = fish.modifiers.new("swim", "CURVE")
modifier.object = spine
modifier.deform_axis = "POS_X"


def envelope(s):  # finray's default: the mackerel fit scaled to 0.1 at the tail
    return 0.1 * (0.02 - 0.0825 * s + 0.1625 * s * s) / 0.1


def pose(phase):
    for p, s in zip(spline.points, greville):
        x = p.co[0]
        p.co = (x, 0, envelope(s) * math.sin(2 * math.pi * s - phase), 1)


depsgraph = bpy.context.evaluated_depsgraph_get()
times, probe = [], []
for r in range(repeats + 1):
    pose(0.4 * (r + 1))
    t0 = time.perf_counter()
    bpy.context.view_layer.update()  # evaluates the Curve modifier
    evaluated = fish.evaluated_get(depsgraph)
    dt = time.perf_counter() - t0
    probe.append(evaluated.data.vertices[len(evaluated.data.vertices) - 1].co.z)
    if r > 0:  # the first update also builds caches
        times.append(dt)

vertices = len(fish.data.vertices)
median = statistics.median(times)
result = {
    "peer": "blender " + bpy.app.version_string + " curve modifier",
    "vertices": vertices,
    "threads": bpy.app.driver_namespace.get("threads", None) or __import__("os").cpu_count(),
    "deform_ms": median * 1e3,
    "deform_mverts_per_s": vertices / median / 1e6,
    "moved": len(set(round(z, 6) for z in probe)) > 1,  # the evaluated tail did move between frames
}
if as_json:
    print("FINRAY_PEER " + json.dumps(result))
else:
    print("blender curve modifier: %d vertices, median %.2f ms per frame, %.2f Mvertices/s (moved: %s)"
          % (vertices, median * 1e3, result["deform_mverts_per_s"], result["moved"]))
