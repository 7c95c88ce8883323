# Blender (3.4, headless) side of the export checks and the Cycles benchmark (issue 5): imports a
# `gesturetrace export` GLB, then either compares joint world positions with `gesturetrace motion --csv`
# (--import-check) or renders frames with Cycles under settings matched to gesturetrace (--render).
# Run: blender -b --factory-startup -noaudio -P tools/cycles_render.py -- --import-check FILE.glb --csv M.csv
#      blender -b --factory-startup -noaudio -P tools/cycles_render.py -- --render FILE.glb --out DIR ...
import argparse
import json
import math
import os
import struct
import sys
import time

import numpy as np

np.bool = bool  # Debian 12's numpy 1.24 dropped np.bool, which Blender 3.4's glTF importer still uses

import bpy  # noqa: E402


def glb_json(path):
    with open(path, "rb") as f:
        head = f.read(20)
        magic, _version, _length, chunk_len, chunk_type = struct.unpack("<4sIIII", head)
        if magic != b"glTF" or chunk_type != 0x4E4F534A:
            raise SystemExit(f"{path}: not a GLB with a JSON chunk")
        return json.loads(f.read(chunk_len))


def parse_frames(spec, last):
    out = []
    for part in spec.split(","):
        if "-" in part:
            a, b = part.split("-")
            out.extend(range(int(a), int(b) + 1))
        else:
            out.append(int(part))
    return [f for f in out if 1 <= f <= last]


def import_glb(path, lighting_mode):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = 24
    scene.render.fps_base = 1.0
    bpy.ops.import_scene.gltf(filepath=path, convert_lighting_mode=lighting_mode)
    doc = glb_json(path)
    extras = doc["scenes"][doc.get("scene", 0)].get("extras", {}).get("gesturetrace", {})
    fps = float(extras.get("fps", 24))
    if abs(fps - 24) > 1e-9:  # key times are frame / fps; Blender places keys at time * scene fps
        scene.render.fps = int(round(fps)) if abs(fps - round(fps)) < 1e-9 else 24
    scene.frame_start = int(extras.get("frame_start", 1))
    scene.frame_end = int(extras.get("frame_end", scene.frame_end))
    return doc, extras


def import_check(args):
    doc, extras = import_glb(args.import_check, "COMPAT")
    scene = bpy.context.scene
    want = {}  # (frame, joint) -> glTF world position
    with open(args.csv) as f:
        header = f.readline().strip().split(",")
        col = {name: i for i, name in enumerate(header)}
        for line in f:
            c = line.strip().split(",")
            want[(int(c[col["frame"]]), c[col["joint"]])] = (float(c[col["x"]]), float(c[col["y"]]), float(c[col["z"]]))
    last = max(fr for fr, _ in want)
    frames = parse_frames(args.frames, last) if args.frames else list(range(1, last + 1))
    joints = args.joints.split(",") if args.joints else sorted({j for _, j in want})
    objects = {o.name: o for o in scene.objects}
    # A rigid hand's joints import as objects; a skinned hand's (glTF skin) as bones of an armature, whose
    # head is the joint node's origin, posed by the animation.
    bones = {}
    for o in scene.objects:
        if o.type == "ARMATURE":
            for b in o.pose.bones:
                bones.setdefault(b.name, (o, b))
    missing = [j for j in joints if j not in objects and j not in bones]
    if missing:
        raise SystemExit(f"import-check: joints missing after import: {missing}")

    def joint_world(j):
        if j in objects:
            return objects[j].matrix_world.translation
        arm, bone = bones[j]
        return arm.matrix_world @ bone.head

    worst, worst_at, count = 0.0, None, 0
    kinds = {"objects": sum(j in objects for j in joints), "bones": sum(j not in objects for j in joints)}
    for fr in frames:
        scene.frame_set(fr)
        for j in joints:
            p = joint_world(j)
            x, y, z = want[(fr, j)]
            # glTF +Y up -> Blender +Z up: (x, y, z) -> (x, -z, y)
            err = math.dist((p.x, p.y, p.z), (x, -z, y))
            count += 1
            if err > worst:
                worst, worst_at = err, (fr, j)
    result = {"frames": len(frames), "joints": len(joints), "joints_as": kinds, "positions": count, "max_error_m": worst,
              "worst": worst_at, "tolerance_m": args.tolerance,
              "blender_frame_range": [scene.frame_start, scene.frame_end]}
    print("IMPORT-CHECK " + json.dumps(result))
    return 0 if worst <= args.tolerance else 1


def subsurface_params(mat):
    """extras.subsurface of a glTF material ({"radius_mm": [r, g, b], "ior": 1.4}, as gesturetrace export
    writes the scene's skin), which Blender's importer keeps as a custom property; None when absent."""
    p = mat.get("subsurface")
    if p is None:
        return None
    p = p.to_dict() if hasattr(p, "to_dict") else dict(p)
    return {"radius_mm": [float(v) for v in p["radius_mm"]], "ior": float(p.get("ior", 1.4))}


def subsurface_materials():
    """Materials with extras.subsurface -> Cycles' Principled random-walk subsurface scattering, matched to
    gesturetrace's (render/subsurface.*): Subsurface 1 (the bssrdf replaces the diffuse base), Subsurface
    Colour = the base colour (both invert it to the walk's single-scattering albedo with the same
    Chiang-Kutz-Burley fit), anisotropy 0, and the radius such that Cycles' free-flight mean free path
    equals ours. Cycles 3.4 scales the radius before the walk: RANDOM_WALK_FIXED_RADIUS by 1 / (4 pi),
    RANDOM_WALK by an albedo- and IOR-dependent factor; the fixed-radius method with 4 pi x the mean free path
    is therefore exactly sigma_t = 1 / radius per channel. Specular = F0 / 0.08 of the coat's IOR."""
    count = 0
    for mat in bpy.data.materials:
        sss = subsurface_params(mat)
        if sss is None or not mat.use_nodes:
            continue
        nodes = [n for n in mat.node_tree.nodes if n.type == "BSDF_PRINCIPLED"]
        if not nodes:
            raise SystemExit(f"cycles_render: material {mat.name} has subsurface extras but no Principled BSDF")
        n = nodes[0]
        base = n.inputs["Base Color"].default_value
        n.subsurface_method = "RANDOM_WALK_FIXED_RADIUS"
        n.inputs["Subsurface"].default_value = 1.0
        n.inputs["Subsurface Color"].default_value = (base[0], base[1], base[2], 1.0)
        n.inputs["Subsurface Radius"].default_value = tuple(4.0 * math.pi * r * 1e-3 for r in sss["radius_mm"])
        n.inputs["Subsurface Anisotropy"].default_value = 0.0
        if "Subsurface IOR" in n.inputs:
            n.inputs["Subsurface IOR"].default_value = sss["ior"]
        f0 = ((sss["ior"] - 1.0) / (sss["ior"] + 1.0)) ** 2
        n.inputs["Specular"].default_value = f0 / 0.08
        mat["gesturetrace_subsurface"] = True
        count += 1
    if count:
        print(f"cycles_render: {count} random-walk subsurface material(s)", file=sys.stderr)


def lambert_materials(albedo, clay=False, keep_subsurface=False):
    """Every non-emissive material -> one Diffuse BSDF of the given albedo (or, with clay, a Principled BSDF
    like gesturetrace's white-clay: dielectric, roughness 0.6); emitters -> pure Emission. keep_subsurface
    leaves the subsurface (skin) materials as subsurface_materials() made them (gesturetrace's lambert-sss)."""
    for mat in bpy.data.materials:
        if not mat.use_nodes:
            continue
        if keep_subsurface and mat.get("gesturetrace_subsurface"):
            continue
        nt = mat.node_tree
        strength, color = 0.0, (0, 0, 0, 1)
        for n in nt.nodes:
            if n.type == "BSDF_PRINCIPLED":
                e = n.inputs["Emission"].default_value
                s = n.inputs["Emission Strength"].default_value
                if max(e[0], e[1], e[2]) * s > 0:
                    strength, color = s, (e[0], e[1], e[2], 1)
            elif n.type == "EMISSION":
                e = n.inputs["Color"].default_value
                strength, color = n.inputs["Strength"].default_value, (e[0], e[1], e[2], 1)
        for n in list(nt.nodes):
            nt.nodes.remove(n)
        out = nt.nodes.new("ShaderNodeOutputMaterial")
        if strength > 0:
            em = nt.nodes.new("ShaderNodeEmission")
            em.inputs["Color"].default_value = color
            em.inputs["Strength"].default_value = strength
            nt.links.new(em.outputs[0], out.inputs["Surface"])
        elif clay:
            d = nt.nodes.new("ShaderNodeBsdfPrincipled")
            d.inputs["Base Color"].default_value = (albedo, albedo, albedo, 1)
            d.inputs["Roughness"].default_value = 0.6
            d.inputs["Metallic"].default_value = 0.0
            d.inputs["Specular"].default_value = 0.5  # F0 = 0.04, IOR 1.5
            nt.links.new(d.outputs[0], out.inputs["Surface"])
        else:
            d = nt.nodes.new("ShaderNodeBsdfDiffuse")
            d.inputs["Color"].default_value = (albedo, albedo, albedo, 1)
            d.inputs["Roughness"].default_value = 0.0  # Lambert
            nt.links.new(d.outputs[0], out.inputs["Surface"])


def one_sided_emitters():
    """glTF emitters that are not doubleSided emit from their front face only in gesturetrace (the studio
    rig's and the benchmark's area lights), while a Cycles emission shader emits from both faces: wrap each
    such material's surface in a Mix Shader that shows black diffuse on back faces. Blender's glTF importer
    marks single-sided materials with use_backface_culling."""
    for mat in bpy.data.materials:
        if not mat.use_nodes or not mat.use_backface_culling:
            continue
        nt = mat.node_tree
        emits = False
        for n in nt.nodes:
            if n.type == "BSDF_PRINCIPLED":
                e = n.inputs["Emission"].default_value
                emits |= max(e[0], e[1], e[2]) * n.inputs["Emission Strength"].default_value > 0
            elif n.type == "EMISSION":
                e = n.inputs["Color"].default_value
                emits |= max(e[0], e[1], e[2]) * n.inputs["Strength"].default_value > 0
        outs = [n for n in nt.nodes if n.type == "OUTPUT_MATERIAL"]
        if not emits or not outs or not outs[0].inputs["Surface"].links:
            continue
        out = outs[0]
        front = out.inputs["Surface"].links[0].from_socket
        mix = nt.nodes.new("ShaderNodeMixShader")
        geo = nt.nodes.new("ShaderNodeNewGeometry")
        back = nt.nodes.new("ShaderNodeBsdfDiffuse")
        back.inputs["Color"].default_value = (0, 0, 0, 1)
        nt.links.new(geo.outputs["Backfacing"], mix.inputs["Fac"])
        nt.links.new(front, mix.inputs[1])
        nt.links.new(back.outputs[0], mix.inputs[2])
        nt.links.new(mix.outputs[0], out.inputs["Surface"])


def setup_world(env):
    world = bpy.data.worlds.new("gesturetrace-environment")
    bpy.context.scene.world = world
    world.use_nodes = True
    bg = world.node_tree.nodes["Background"]
    if env.get("type", "constant") == "constant":
        c = env.get("color", [0, 0, 0])
        bg.inputs["Color"].default_value = (c[0], c[1], c[2], 1)
        bg.inputs["Strength"].default_value = float(env.get("strength", 1.0))
    else:
        # A lat-long map in gesturetrace's convention (render/environment.cpp): u = 0.5 + (psi + r) / 2pi for
        # the glTF direction (sin psi, 0, -cos psi) and the map rotation r = rotation_deg about +Y. Blender's
        # equirectangular lookup of its Z-up direction (x, -z, y) rotated by a about Z gives
        # u = 0.25 + (psi - a) / 2pi, so a = -(90 deg + rotation_deg). Checked per quadrant with a four-colour
        # map by cli.cycles_env_orientation (--env-orientation-check) (the earlier 90 - rotation_deg turned the sky 180 deg).
        nt = world.node_tree
        tex = nt.nodes.new("ShaderNodeTexEnvironment")
        tex.image = bpy.data.images.load(os.path.abspath(env["map"]))
        tex.image.colorspace_settings.name = "Linear"
        tex.interpolation = "Closest"  # gesturetrace looks maps up nearest-texel
        coord = nt.nodes.new("ShaderNodeTexCoord")
        mapping = nt.nodes.new("ShaderNodeMapping")
        mapping.vector_type = "POINT"
        mapping.inputs["Rotation"].default_value = (0.0, 0.0, -math.radians(90.0 + float(env.get("rotation_deg", 0.0))))
        nt.links.new(coord.outputs["Generated"], mapping.inputs["Vector"])
        nt.links.new(mapping.outputs["Vector"], tex.inputs["Vector"])
        nt.links.new(tex.outputs["Color"], bg.inputs["Color"])
        bg.inputs["Strength"].default_value = float(env.get("strength", 1.0))


def render(args):
    doc, extras = import_glb(args.render, "COMPAT")
    scene = bpy.context.scene
    cam = [o for o in scene.objects if o.type == "CAMERA"]
    if not cam:
        raise SystemExit("render: the GLB has no camera")
    scene.camera = cam[0]
    for o in scene.objects:
        if o.type == "LIGHT":
            o.data.shadow_soft_size = 0.0  # KHR_lights_punctual lights are points
            if o.data.type == "SPOT":
                print("cycles_render: spot falloff differs (Blender smoothstep blend vs glTF)", file=sys.stderr)
        a = o.get("gesturetrace_area_light")
        if a is not None and not a.get("visible_to_camera", False):
            o.visible_camera = False
    subsurface_materials()
    if args.lambert or args.clay:
        lambert_materials(args.albedo, clay=args.clay, keep_subsurface=args.keep_sss)
    one_sided_emitters()
    setup_world(extras.get("environment", {}))
    w, h = (int(v) for v in args.resolution.lower().split("x"))
    r = scene.render
    r.engine = "CYCLES"
    r.resolution_x, r.resolution_y, r.resolution_percentage = w, h, 100
    r.threads_mode = "FIXED"
    r.threads = args.threads
    r.use_persistent_data = True
    r.use_motion_blur = False
    r.film_transparent = False
    r.filter_size = 3.0  # Blackman-Harris over the whole support: gesturetrace's filter_radius_px 1.5 is half of it
    c = scene.cycles
    c.device = "CPU"
    c.samples = args.spp
    c.use_adaptive_sampling = False
    c.use_denoising = False
    c.seed = args.seed
    c.use_animated_seed = False
    c.max_bounces = args.max_depth
    c.diffuse_bounces = c.glossy_bounces = c.transmission_bounces = args.max_depth
    c.volume_bounces = 0
    c.transparent_max_bounces = args.max_depth
    c.sample_clamp_direct = 0.0
    c.sample_clamp_indirect = 0.0  # gesturetrace clamp 0 = off (Cycles defaults to 10)
    c.blur_glossy = 0.0
    c.light_sampling_threshold = 0.0
    c.pixel_filter_type = "BLACKMAN_HARRIS"
    c.filter_width = 3.0  # Cycles' width is the whole support (gesturetrace: radius 1.5 = width 3)
    c.film_exposure = 1.0  # multiplier 1 = 0 stops
    scene.view_settings.view_transform = "Standard"
    scene.view_settings.look = "None"
    scene.view_settings.exposure = 0.0
    scene.view_settings.gamma = 1.0
    r.image_settings.file_format = "OPEN_EXR"
    r.image_settings.color_depth = "32"
    r.image_settings.color_mode = "RGBA"
    r.image_settings.exr_codec = "ZIP"
    os.makedirs(args.out, exist_ok=True)
    frames = parse_frames(args.frames, scene.frame_end)
    times = []
    for fr in frames:
        t0 = time.perf_counter()
        scene.frame_set(fr)
        r.filepath = os.path.join(args.out, f"frame.{fr:04d}.exr")
        bpy.ops.render.render(write_still=True)
        times.append(time.perf_counter() - t0)
        print(f"CYCLES-FRAME {fr} {times[-1]:.3f}", flush=True)
    print("CYCLES-RENDER " + json.dumps({"frames": len(frames), "seconds": times, "spp": args.spp,
                                         "resolution": [w, h], "threads": args.threads}))
    return 0


def env_orientation_check(args):
    """Renders a lat-long map of 4 x 2 coloured cells (a quadrant of u by a half of v each) through setup_world
    and looks along glTF directions at four azimuths, 30 deg above and below the horizon at rotation 0 and
    above it at rotation 90 deg: each must show the cell gesturetrace's lookup picks (render/environment.cpp:
    u = 0.5 + (psi + r) / 2pi for the glTF direction (sin psi, ., -cos psi), v = polar angle from +Y / pi,
    row 0 at the top)."""
    from mathutils import Vector
    import tempfile
    w, h = 64, 32
    def cell_colour(q, top):  # the eight 0/1 colours, one per cell (0 and 1 survive any transfer curve)
        i = q * 2 + (1 if top else 0)
        return (float(i & 1), float((i >> 1) & 1), float((i >> 2) & 1))
    bpy.ops.wm.read_factory_settings(use_empty=True)
    img = bpy.data.images.new("cells", w, h, float_buffer=True)
    px = []
    for row in range(h):  # Blender rows run bottom to top
        top = row >= h // 2
        for col in range(w):
            px += list(cell_colour(col * 4 // w, top)) + [1.0]
    img.pixels = px
    tmp = tempfile.mkdtemp(prefix="gt-env-orientation-")
    path = os.path.join(tmp, "cells.exr")
    img.filepath_raw = path
    img.file_format = "OPEN_EXR"
    img.save()
    failures, checked = [], 0
    for rot, elevations in ((0.0, (30.0, -30.0)), (90.0, (30.0,))):  # 0: offset and up/down; 90: the sense
        bpy.ops.wm.read_factory_settings(use_empty=True)
        scene = bpy.context.scene
        setup_world({"type": "map", "map": path, "rotation_deg": rot})
        cam = bpy.data.objects.new("cam", bpy.data.cameras.new("cam"))
        scene.collection.objects.link(cam)
        scene.camera = cam
        cam.data.angle = math.radians(2)
        r = scene.render
        r.engine = "CYCLES"
        r.resolution_x = r.resolution_y = 2
        r.image_settings.file_format = "OPEN_EXR"
        r.filepath = os.path.join(tmp, "view.exr")
        scene.cycles.samples = 1
        scene.cycles.use_denoising = False
        scene.view_settings.view_transform = "Standard"
        for psi_deg in (-135.0, -45.0, 45.0, 135.0):
            for el_deg in elevations:
                psi, el = math.radians(psi_deg), math.radians(el_deg)
                g = (math.cos(el) * math.sin(psi), math.sin(el), -math.cos(el) * math.cos(psi))
                u = (0.5 + (psi + math.radians(rot)) / (2 * math.pi)) % 1.0
                want = cell_colour(int(u * 4) % 4, el > 0)
                cam.rotation_euler = Vector((g[0], -g[2], g[1])).to_track_quat("-Z", "Y").to_euler()
                bpy.ops.render.render(write_still=True)
                view = bpy.data.images.load(r.filepath, check_existing=False)
                got = tuple(view.pixels[:3])
                bpy.data.images.remove(view)
                checked += 1
                if max(abs(a - b) for a, b in zip(got, want)) > 1e-3:
                    failures.append({"rotation_deg": rot, "psi_deg": psi_deg, "elevation_deg": el_deg,
                                     "want": want, "got": [round(v, 3) for v in got]})
    print("ENV-ORIENTATION " + json.dumps({"checked": checked, "failures": failures}))
    return 0 if not failures else 1


def main():
    argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    ap = argparse.ArgumentParser(prog="cycles_render.py")
    ap.add_argument("--import-check", metavar="GLB")
    ap.add_argument("--env-orientation-check", action="store_true",
                    help="check that environment maps face the same way in Cycles as in gesturetrace")
    ap.add_argument("--csv", help="gesturetrace motion SCENE --csv output (world metres, glTF axes)")
    ap.add_argument("--frames", help="e.g. 1-24 or 1,12,24 (default: all)")
    ap.add_argument("--joints", help="comma list of WebXR joint names (default: all in the CSV)")
    ap.add_argument("--tolerance", type=float, default=1e-3)
    ap.add_argument("--render", metavar="GLB")
    ap.add_argument("--out")
    ap.add_argument("--resolution", default="640x480")
    ap.add_argument("--spp", type=int, default=16)
    ap.add_argument("--threads", type=int, default=2)
    ap.add_argument("--max-depth", type=int, default=8)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--lambert", action="store_true", help="Diffuse BSDF of --albedo on every non-emissive surface")
    ap.add_argument("--clay", action="store_true", help="Principled BSDF like gesturetrace's white-clay on every surface")
    ap.add_argument("--albedo", type=float, default=0.8)
    ap.add_argument("--keep-sss", action="store_true",
                    help="with --lambert: subsurface (skin) materials keep their random walk (gesturetrace lambert-sss)")
    args = ap.parse_args(argv)
    if args.import_check:
        if not args.csv:
            ap.error("--import-check needs --csv")
        return import_check(args)
    if args.env_orientation_check:
        return env_orientation_check(args)
    if args.render:
        if not args.out:
            ap.error("--render needs --out")
        return render(args)
    ap.error("give --import-check, --env-orientation-check or --render")


if __name__ == "__main__":
    try:
        code = main()
    except SystemExit as e:
        code = e.code if isinstance(e.code, int) else (print(e.code, file=sys.stderr) or 2)
    sys.stdout.flush()
    os._exit(code or 0)
