# SPDX-License-Identifier: Apache-2.0
"""Crease's renderer against Blender Cycles on one scene, in one run: LeePerrySmith from the
shared data (no subdivision, the OBJ's normals: custom split normals in Blender), Lambert albedo
0.5, one directional light, a black background, 640 x 480, a box pixel filter of width 1, clamps
and adaptive sampling off, Cycles' shadow-terminator offsets 0, two threads each.

For each renderer, direct light only and with three bounces: renders at 4 to 256 samples per
pixel and a 2048-spp reference of its own, the relative RMSE of each against it (over every
pixel and channel, relative to the reference's mean), the sampling time (Crease: its sample
passes as it reports them; Cycles: the render's time less its fixed cost, from a line through
its 1- and 2-sample times) and the whole process's: each renderer run as its own process from
files on disk to an EXR on disk (`crease render SCENE.json`; `blender -b --factory-startup
FILE.blend -f 1`, the scene saved from this session), start-up, scene loading and BVH included.
Then the time each needs to reach 1% and 0.5% (log-log interpolation between the measured
points), by sampling time and by whole process, and the ratios. Also the agreement of
the two references (mean relative difference over the face) and in the silhouette band, the
pixels whose Crease normal has N.V < 0.05.

usage: blender -b --factory-startup --python bench/cycles_comparison.py -- CREASE_EXE OUT_DIR
Needs Debian's blender and openimageio-tools (oiiotool); exits 77 without the shared data."""
import json
import math
import os
import re
import subprocess
import sys
import time
from array import array

import bpy

args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
if len(args) != 2:
    sys.exit(__doc__)
CREASE, OUT = os.path.abspath(args[0]), os.path.abspath(args[1])
HERE = os.path.dirname(os.path.abspath(__file__))
OBJ = os.path.normpath(os.path.join(
    os.environ.get("CREASE_SHARED_DATA", os.path.join(HERE, "..", "..", "shared", "data")),
    "meshes", "LeePerrySmith", "LeePerrySmith.obj"))
if not os.path.exists(OBJ):
    print(f"SKIP: {OBJ} is missing (set CREASE_SHARED_DATA)")
    sys.exit(77)
os.makedirs(OUT, exist_ok=True)

W, H = 640, 480
EYE, TARGET, UP, FOV = (0.0, 0.5, 14.0), (0.0, 0.0, 0.0), (0.0, 1.0, 0.0), 35.0
LIGHT = (0.4, 0.5, 0.8)  # toward the light
IRRADIANCE = 3.0
SPP = (4, 16, 64, 256)
REFERENCE_SPP = 2048


def normalized(v):
    n = math.sqrt(sum(c * c for c in v))
    return tuple(c / n for c in v)


def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def read_rgb(path, channels="R,G,B"):
    """Three channels of an EXR as a flat array: copied by oiiotool into a plain RGB EXR first,
    which Blender's loader reads (it does not read layered channels such as N.x)."""
    renamed = path[:-4] + "_rgb.exr"
    subprocess.run(["oiiotool", path, "--ch", channels, "--chnames", "R,G,B", "-d", "float",
                    "-o", renamed], check=True)
    path = renamed
    image = bpy.data.images.load(path, check_existing=False)
    pixels = array("f", [0.0]) * (len(image.pixels))
    image.pixels.foreach_get(pixels)
    w, h = image.size
    bpy.data.images.remove(image)
    # Blender's rows run bottom-up; both renderers' images go through here alike.
    rgb = array("f", [0.0]) * (w * h * 3)
    for i in range(w * h):
        rgb[3 * i:3 * i + 3] = pixels[4 * i:4 * i + 3]
    return rgb


def relative_rmse(image, reference):
    squares = sum((a - b) ** 2 for a, b in zip(image, reference))
    mean = sum(reference) / len(reference)
    return math.sqrt(squares / len(reference)) / mean


# --- Crease ---------------------------------------------------------------------------------
def crease_scene(depth, spp, aovs):
    scene = {
        "camera": {"eye": list(EYE), "target": list(TARGET), "up": list(UP), "fov_deg": FOV,
                   "width": W, "height": H},
        "meshes": [{"obj": OBJ, "subdiv": {"scheme": "none"}, "material": "grey"}],
        "materials": {"grey": {"type": "lambert", "albedo": [0.5, 0.5, 0.5]}},
        "lights": [{"type": "directional", "direction": list(LIGHT),
                    "irradiance": [IRRADIANCE] * 3}],
        "samples": spp, "max_depth": depth, "aovs": aovs}
    path = os.path.join(OUT, f"crease_d{depth}_{spp}.json")
    with open(path, "w") as f:
        json.dump(scene, f)
    return path


def crease_render(depth, spp, aovs=()):
    exr = os.path.join(OUT, f"crease_d{depth}_{spp}.exr")
    start = time.monotonic()
    r = subprocess.run([CREASE, "render", crease_scene(depth, spp, list(aovs)), "-o", exr,
                        "--threads", "2"], capture_output=True, text=True, check=True)
    whole = time.monotonic() - start
    sampling = sum(float(m.group(1)) for m in
                   re.finditer(r"sample pass \d+/\d+ ([0-9.]+)s", r.stdout + r.stderr))
    return exr, sampling, whole


# --- Cycles ---------------------------------------------------------------------------------
def cycles_setup():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.wm.obj_import(filepath=OBJ, forward_axis="Y", up_axis="Z")  # the file's own axes
    face = bpy.context.selected_objects[0]
    for attr in ("shadow_terminator_offset", "shadow_terminator_geometry_offset"):
        for owner in (face, getattr(face, "cycles", None)):
            if owner is not None and hasattr(owner, attr):
                setattr(owner, attr, 0.0)
    material = bpy.data.materials.new("grey")
    material.use_nodes = True
    nodes = material.node_tree.nodes
    nodes.clear()
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (0.5, 0.5, 0.5, 1)
    output = nodes.new("ShaderNodeOutputMaterial")
    material.node_tree.links.new(diffuse.outputs["BSDF"], output.inputs["Surface"])
    face.data.materials.clear()
    face.data.materials.append(material)

    scene = bpy.context.scene
    world = bpy.data.worlds.new("black")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0
    scene.world = world

    # Camera: looks down its −z with +y up; the horizontal field of view as Crease's.
    z = normalized(tuple(e - t for e, t in zip(EYE, TARGET)))
    x = normalized(cross(UP, z))
    y = cross(z, x)
    camera_data = bpy.data.cameras.new("camera")
    camera_data.sensor_fit = "HORIZONTAL"
    camera_data.angle = math.radians(FOV)
    camera = bpy.data.objects.new("camera", camera_data)
    scene.collection.objects.link(camera)
    import mathutils
    camera.matrix_world = mathutils.Matrix(((x[0], y[0], z[0], EYE[0]),
                                            (x[1], y[1], z[1], EYE[1]),
                                            (x[2], y[2], z[2], EYE[2]), (0, 0, 0, 1)))
    scene.camera = camera
    # The sun shines along its −z: its +z toward the light; strength is irradiance in W/m².
    sun_data = bpy.data.lights.new("sun", "SUN")
    sun_data.energy = IRRADIANCE
    sun_data.angle = 0
    sun = bpy.data.objects.new("sun", sun_data)
    scene.collection.objects.link(sun)
    lz = normalized(LIGHT)
    lx = normalized(cross((0.0, 1.0, 0.0) if abs(lz[1]) < 0.9 else (1.0, 0.0, 0.0), lz))
    ly = cross(lz, lx)
    sun.matrix_world = mathutils.Matrix(((lx[0], ly[0], lz[0], 0), (lx[1], ly[1], lz[1], 0),
                                         (lx[2], ly[2], lz[2], 0), (0, 0, 0, 1)))

    scene.render.engine = "CYCLES"
    c = scene.cycles
    c.device = "CPU"
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.seed = 0
    c.sample_clamp_direct = 0
    c.sample_clamp_indirect = 0
    c.pixel_filter_type = "BOX"
    c.filter_width = 1.0
    c.caustics_reflective = c.caustics_refractive = True
    c.blur_glossy = 0
    scene.render.resolution_x, scene.render.resolution_y = W, H
    scene.render.resolution_percentage = 100
    scene.render.threads_mode = "FIXED"
    scene.render.threads = 2
    scene.render.film_transparent = False
    scene.view_settings.view_transform = "Standard"
    scene.render.image_settings.file_format = "OPEN_EXR"
    scene.render.image_settings.color_depth = "32"
    scene.render.use_persistent_data = False


def set_cycles_samples(depth, spp):
    c = bpy.context.scene.cycles
    c.samples = spp
    bounces = depth - 1
    c.max_bounces = c.diffuse_bounces = bounces
    c.glossy_bounces = c.transmission_bounces = c.transparent_max_bounces = bounces
    c.volume_bounces = 0


def cycles_render(depth, spp):
    scene = bpy.context.scene
    set_cycles_samples(depth, spp)
    exr = os.path.join(OUT, f"cycles_d{depth}_{spp}.exr")
    scene.render.filepath = exr
    start = time.monotonic()
    bpy.ops.render.render(write_still=True)
    return exr, time.monotonic() - start


def cycles_process(depth, spp):
    """Cycles as a process of its own: this session's scene saved at `spp` and `depth`, then
    rendered by a fresh `blender -b`; the EXR it wrote and the process's time."""
    scene = bpy.context.scene
    set_cycles_samples(depth, spp)
    base = os.path.join(OUT, f"cycles_process_d{depth}_{spp}_")
    scene.render.filepath = base + "#"
    blend = os.path.join(OUT, f"cycles_d{depth}_{spp}.blend")
    bpy.ops.wm.save_as_mainfile(filepath=blend, copy=True)
    start = time.monotonic()
    subprocess.run([bpy.app.binary_path, "-b", "--factory-startup", blend, "-f", "1"],
                   capture_output=True, text=True, check=True)
    return base + "1.exr", time.monotonic() - start


def time_to(points, target):
    """Time at which log(error) reaches log(target), interpolated in log-log between points."""
    points = sorted(points)
    for (t0, e0), (t1, e1) in zip(points, points[1:]):
        if e1 <= target <= e0:
            f = math.log(target / e0) / math.log(e1 / e0)
            return math.exp(math.log(t0) + f * math.log(t1 / t0))
    (t0, e0), (t1, e1) = points[-2], points[-1]  # beyond the last point: the last segment's line
    f = math.log(target / e0) / math.log(e1 / e0)
    return math.exp(math.log(t0) + f * math.log(t1 / t0))


def main():
    cycles_setup()
    results = {}
    for depth, label in ((1, "direct light"), (4, "three bounces")):
        ref_c, _, _ = crease_render(depth, REFERENCE_SPP, ["N"])
        ref_y, _ = cycles_render(depth, REFERENCE_SPP)
        a, b = read_rgb(ref_c), read_rgb(ref_y)
        # Cycles' fixed cost (scene sync, BVH) from its 1- and 2-sample times.
        t1 = cycles_render(depth, 1)[1]
        t2 = cycles_render(depth, 2)[1]
        fixed = max(0.0, 2 * t1 - t2)
        rows = {"crease": [], "cycles": []}
        for spp in SPP:
            exr, sampling, whole = crease_render(depth, spp)
            rows["crease"].append((spp, sampling, whole, relative_rmse(read_rgb(exr), a)))
            exr, inside = cycles_render(depth, spp)
            rmse = relative_rmse(read_rgb(exr), b)
            exr, whole = cycles_process(depth, spp)
            # The process renders the same image (same seed): its error is the session's.
            assert abs(relative_rmse(read_rgb(exr), b) - rmse) <= 1e-6 + 1e-3 * rmse, exr
            rows["cycles"].append((spp, inside - fixed, whole, rmse))
        # The references against each other: over the face, and in the silhouette band.
        normal = read_rgb(ref_c, "N.x,N.y,N.z")
        face = band = 0
        face_diff = band_a = band_b = 0.0
        view = normalized(tuple(e - t for e, t in zip(EYE, TARGET)))
        for i in range(W * H):
            n = normal[3 * i:3 * i + 3]
            if n[0] == n[1] == n[2] == 0:
                continue
            ya, yb = a[3 * i], b[3 * i]
            if ya <= 0:
                continue
            face += 1
            face_diff += abs(yb - ya) / ya
            if sum(p * q for p, q in zip(n, view)) < 0.05:
                band += 1
                band_a += ya
                band_b += yb
        summary = {
            "rows": rows,
            "reference_mean_relative_difference": face_diff / max(face, 1),
            "silhouette_band_pixels": band,
            "silhouette_band_ratio": band_a / band_b if band_b > 0 else None,
            "time_to": {}}
        for target in (0.01, 0.005):
            tc = time_to([(r[1], r[3]) for r in rows["crease"]], target)
            ty = time_to([(r[1], r[3]) for r in rows["cycles"]], target)
            wc = time_to([(r[2], r[3]) for r in rows["crease"]], target)
            wy = time_to([(r[2], r[3]) for r in rows["cycles"]], target)
            summary["time_to"][str(target)] = {
                "crease_s": tc, "cycles_s": ty, "cycles_over_crease": ty / tc,
                "crease_process_s": wc, "cycles_process_s": wy,
                "process_cycles_over_crease": wy / wc}
        results[label] = summary
        print(f"== {label}")
        for name in ("crease", "cycles"):
            for spp, sampling, whole, rmse in rows[name]:
                print(f"{name:7s} {spp:4d} spp: {100 * rmse:.3f}% in {sampling:.3f} s sampling, "
                      f"{whole:.3f} s whole")
        for target, t in summary["time_to"].items():
            print(f"to {100 * float(target):.1f}%: sampling crease {t['crease_s']:.2f} s, cycles "
                  f"{t['cycles_s']:.2f} s: cycles/crease {t['cycles_over_crease']:.2f}; "
                  f"process crease {t['crease_process_s']:.2f} s, cycles "
                  f"{t['cycles_process_s']:.2f} s: {t['process_cycles_over_crease']:.2f}")
        print(f"references: mean relative difference {100 * summary['reference_mean_relative_difference']:.2f}% "
              f"over the face; silhouette band ({band} px, N.V < 0.05) crease/cycles "
              f"{summary['silhouette_band_ratio']}")
    with open(os.path.join(OUT, "cycles_comparison.json"), "w") as f:
        json.dump(results, f, indent=1)


main()
