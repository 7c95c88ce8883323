#!/usr/bin/env python3
"""Writes the skinned-glTF seeds of the fuzz corpora (issue 18): small stand-ins for models/hand-skin.glb
(whose 3.7 MB would make every input slow) that reach the same code: skins with inverse bind matrices,
JOINTS_n/WEIGHTS_n in each component type glTF allows, several influence sets, a skin whose joints are
named through the scene's joint_map, and a GLB. Run from the repository root:

    python3 tests/fuzz/make_skin_seeds.py

It writes tests/fuzz/corpus/gltf/skin-*.gl* (the scene seeds name them as ../gltf/skin-*.gltf).
tests/cli/bad_input.sh imports model() and write_gltf() for its hostile skins.
"""
import base64
import json
import struct
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
GLTF = ROOT / "tests/fuzz/corpus/gltf"
SKELETON = json.loads((GLTF / "hand-skeleton.gltf").read_text())

# A strip of 6 vertices along the index finger (two quads), wrist to the proximal phalanx.
POSITIONS = [(-0.01, 0.0, 0.0), (0.01, 0.0, 0.0), (-0.01, 0.0, -0.03), (0.01, 0.0, -0.03),
             (-0.01, 0.0, -0.07), (0.01, 0.0, -0.07)]
INDICES = [0, 1, 2, 2, 1, 3, 2, 3, 4, 4, 3, 5]
# Skin joint slots: 0 wrist, 1 index metacarpal, 2 index proximal (node indices of hand-skeleton.gltf).
JOINT_NODES = [0, 5, 6]
INFLUENCES = [[(0, 1.0)], [(0, 0.75), (1, 0.25)], [(1, 0.5), (2, 0.5)], [(1, 0.4), (2, 0.6)],
              [(2, 1.0)], [(2, 0.9), (1, 0.1)]]


class Buffer:
    def __init__(self):
        self.data = bytearray()
        self.views, self.accessors = [], []

    def add(self, fmt, values, component, kind, count, normalized=False, minmax=None):
        while len(self.data) % 4:
            self.data.append(0)
        start = len(self.data)
        self.data += struct.pack("<" + fmt * len(values), *values)
        self.views.append({"buffer": 0, "byteOffset": start, "byteLength": len(self.data) - start})
        acc = {"bufferView": len(self.views) - 1, "componentType": component, "count": count, "type": kind}
        if normalized:
            acc["normalized"] = True
        if minmax:
            acc["min"], acc["max"] = minmax
        self.accessors.append(acc)
        return len(self.accessors) - 1


def influences(sets, joint_fmt, weight_fmt, table):
    """JOINTS_s/WEIGHTS_s values for `sets` sets of 4 slots (unused slots: joint 0, weight 0)."""
    joints, weights = [[] for _ in range(sets)], [[] for _ in range(sets)]
    for inf in table:
        slots = inf + [(0, 0.0)] * (4 * sets - len(inf))
        for s in range(sets):
            for j, w in slots[4 * s:4 * s + 4]:
                joints[s].append(j)
                weights[s].append(w if weight_fmt == "f" else round(w * (255 if weight_fmt == "B" else 65535)))
    return joints, weights


def model(sets=1, joint_fmt="B", weight_fmt="f", inverse_bind=True, names=None, table=None, joint_nodes=None):
    """A skinned hand: `table` overrides INFLUENCES (per vertex [(joint slot, weight)]), `joint_nodes`
    the skin's joints (node indices; an index past the skeleton adds a helper node outside the hand)."""
    m = json.loads(json.dumps(SKELETON))
    if names:
        for node, name in names.items():
            m["nodes"][node]["name"] = name
    b = Buffer()
    flat = [c for p in POSITIONS for c in p]
    pos = b.add("f", flat, 5126, "VEC3", len(POSITIONS),
                minmax=([min(p[i] for p in POSITIONS) for i in range(3)],
                        [max(p[i] for p in POSITIONS) for i in range(3)]))
    idx = b.add("H", INDICES, 5123, "SCALAR", len(INDICES))
    attributes = {"POSITION": pos}
    joints, weights = influences(sets, joint_fmt, weight_fmt, table or INFLUENCES)
    jcomp = {"B": 5121, "H": 5123}[joint_fmt]
    wcomp = {"f": 5126, "B": 5121, "H": 5123}[weight_fmt]
    for s in range(sets):
        attributes[f"JOINTS_{s}"] = b.add(joint_fmt, joints[s], jcomp, "VEC4", len(POSITIONS))
        attributes[f"WEIGHTS_{s}"] = b.add(weight_fmt, weights[s], wcomp, "VEC4", len(POSITIONS),
                                           normalized=weight_fmt != "f")
    skin = {"joints": joint_nodes or JOINT_NODES, "skeleton": 0}
    for node in skin["joints"]:
        while node >= len(m["nodes"]):
            m["nodes"].append({"name": f"helper-{len(m['nodes'])}"})
            m["scenes"][0]["nodes"].append(len(m["nodes"]) - 1)
    if inverse_bind:
        # Inverse bind matrices: translations undoing each joint's rest offset along -z (column-major).
        mats = []
        for k, z in enumerate([0.0, 0.0239, 0.0958][:len(skin["joints"])]):
            mats += [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.0107 * (k > 0) * -1, 0, z, 1]
        mats += [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1] * (len(skin["joints"]) - len(mats) // 16)
        skin["inverseBindMatrices"] = b.add("f", mats, 5126, "MAT4", len(skin["joints"]))
    m["meshes"] = [{"name": "skin-strip", "primitives": [{"attributes": attributes, "indices": idx}]}]
    m["skins"] = [skin]
    m["nodes"].append({"name": "hand-skin", "mesh": 0, "skin": 0})
    m["scenes"][0]["nodes"].append(len(m["nodes"]) - 1)
    m["accessors"], m["bufferViews"] = b.accessors, b.views
    return m, bytes(b.data)


def write_gltf(name, m, data, folder=GLTF):
    m["buffers"] = [{"byteLength": len(data),
                     "uri": "data:application/octet-stream;base64," + base64.b64encode(data).decode()}]
    (Path(folder) / name).write_text(json.dumps(m, separators=(",", ":")))


def write_glb(name, m, data):
    m["buffers"] = [{"byteLength": len(data)}]
    text = json.dumps(m, separators=(",", ":")).encode()
    text += b" " * (-len(text) % 4)
    data += b"\0" * (-len(data) % 4)
    body = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(data), 0x004E4942) + data
    (GLTF / name).write_bytes(struct.pack("<III", 0x46546C67, 2, 12 + len(body)) + body)


if __name__ == "__main__":
    write_gltf("skin-hand.gltf", *model())
    write_gltf("skin-hand-8-influences.gltf", *model(sets=2, joint_fmt="H", weight_fmt="B"))
    write_gltf("skin-hand-no-inverse-bind.gltf", *model(weight_fmt="H", inverse_bind=False))
    write_glb("skin-hand.glb", *model())
    # Joints under other names, for scenes with a joint_map (Bone.000 = wrist, ...).
    write_gltf("skin-hand-bone-names.gltf", *model(names={0: "Bone.000", 5: "Bone.005", 6: "Bone.006"}))
