# Import check of a glTF/GLB in Blender's own glTF importer (a second, independent reader besides
# tinygltf and the Khronos validator). Fails (exit 1) if the importer reports a warning or error or if
# the 25 WebXR joint names (src/hand/joints.h kJointNames) are not all present as objects or bones;
# prints object / mesh / triangle counts. Pass --static for a prop without joints (backdrop.glb).
# Usage: blender -b --factory-startup -noaudio -P tools/blender-import-check.py -- FILE.glb [--static]
import os
import re
import sys
import tempfile

import numpy as np

# Debian 12's numpy 1.24 removed np.bool, which Blender 3.4's glTF importer still uses.
if "bool" not in vars(np):
    np.bool = bool

import bpy  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))


def joint_names():
    """The 25 WebXR joint names, read from the project's joints.h so there is one list."""
    text = open(os.path.join(HERE, "..", "src", "hand", "joints.h"), encoding="utf-8").read()
    block = text[text.index("kJointNames"):]
    block = block[: block.index("};")]
    names = re.findall(r'"([a-z-]+)"', block)
    if len(names) != 25:
        raise SystemExit("blender-import-check: could not read 25 joint names from joints.h")
    return names


def import_capturing(path):
    """Run the importer with stdout/stderr (C and Python level) captured; return (result, text)."""
    sys.stdout.flush()
    sys.stderr.flush()
    saved = os.dup(1), os.dup(2)
    with tempfile.TemporaryFile(mode="w+b") as cap:
        os.dup2(cap.fileno(), 1)
        os.dup2(cap.fileno(), 2)
        error = None
        try:
            result = bpy.ops.import_scene.gltf(filepath=path)
        except Exception as e:  # the operator raises RuntimeError on a failed import
            result, error = {"CANCELLED"}, str(e)
        finally:
            sys.stdout.flush()
            sys.stderr.flush()
            os.dup2(saved[0], 1)
            os.dup2(saved[1], 2)
            os.close(saved[0])
            os.close(saved[1])
        cap.seek(0)
        text = cap.read().decode("utf-8", "replace")
    if error:
        text += "\nERROR: " + error
    return result, text


def main():
    args = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
    static = "--static" in args
    files = [a for a in args if not a.startswith("--")]
    if len(files) != 1:
        print("usage: blender -b --factory-startup -noaudio -P blender-import-check.py -- FILE.glb [--static]")
        return 2
    path = os.path.abspath(files[0])
    bpy.ops.wm.read_factory_settings(use_empty=True)
    result, text = import_capturing(path)
    for line in text.splitlines():
        if line.strip():
            print("  importer: " + line)
    problems = [l for l in text.splitlines() if re.search(r"\b(warning|error|traceback)\b", l, re.I)]
    objects = list(bpy.data.objects)
    names = {o.name for o in objects}
    for arm in bpy.data.armatures:
        names.update(b.name for b in arm.bones)
    meshes = [o for o in objects if o.type == "MESH"]
    empties = [o for o in objects if o.type == "EMPTY"]
    tris = sum(len(p.vertices) - 2 for o in meshes for p in o.data.polygons)
    print(f"blender-import-check: {path}: import {sorted(result)}; {len(objects)} objects "
          f"({len(meshes)} meshes, {len(empties)} empties, {len(bpy.data.armatures)} armatures), "
          f"{len(bpy.data.materials)} materials {sorted(m.name for m in bpy.data.materials)}, {tris} triangles")
    ok = "FINISHED" in result and not problems
    for p in problems:
        print("blender-import-check: importer reported: " + p.strip())
    joints = joint_names()
    present = [j for j in joints if j in names]
    if static:
        print(f"blender-import-check: static prop, {len(present)} joint names present (expected 0)")
        ok = ok and not present
    else:
        missing = [j for j in joints if j not in names]
        print(f"blender-import-check: {len(present)}/25 WebXR joint names present as objects/bones"
              + (f"; missing {missing}" if missing else ""))
        ok = ok and not missing
        # Each joint object must be parented to its WebXR parent joint (no helper nodes in this model).
        wrong = [j for j in joints[1:] if j in names and bpy.data.objects[j].parent is None]
        if wrong:
            print(f"blender-import-check: joints without a parent: {wrong}")
            ok = False
    print("blender-import-check: " + ("PASS" if ok else "FAIL"))
    return 0 if ok else 1


code = main()
sys.stdout.flush()
os._exit(code)
