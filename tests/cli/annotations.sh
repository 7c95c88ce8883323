#!/usr/bin/env bash
# Per-frame annotations (issue 15, docs/training-data.md) through the real binary:
# - one run and a split into two runs (reverse order, other thread count) give byte-identical merged
#   annotations.coco.json, keypoints.csv, parts.json;
# - the COCO JSON passes a schema check of every field (Debian has no python3-pycocotools: apt-cache
#   search finds none) and each bbox contains its visible keypoints;
# - round trip: `gesturetrace decode --static` of keypoints.csv reads the rendered gesture on held frames
#   of every render-library gesture from three cameras, and from 130 random cameras with random hand scale,
#   wrist and proportions (rates printed; at least 80 % required);
# - bad input (output.annotations not a boolean): exit 2, one line naming the scene and field, nothing written.
#   tests/cli/annotations.sh GESTURETRACE SOURCE_DIR BUILD_DIR
set -uo pipefail
bin=$1 src=$2
work=$(mktemp -d /tmp/gt-annotations.XXXXXX)
trap 'rm -rf "$work"' EXIT
M=$src/models
fail() { echo "FAIL: $*"; exit 1; }

gestures=$(python3 -c "import json; print(', '.join('\"%s\"' % g['name'] for g in json.load(open('$M/gestures.json'))['gestures']))")
scene() {  # scene NAME CAMERA
  cat >"$work/$1.json" <<EOT
{"hand": "$M/hand-bones.glb", "gestures": "$M/gestures.json", "decoding": "$M/decoding.json",
 "sequence": {"gestures": [$gestures], "minor_frames": 2, "hold_frames": 2},
 "camera": $2,
 "render": {"resolution": [64, 48], "spp": 1, "max_depth": 2, "seed": 3, "shutter": 0},
 "output": {"name": "hand.####", "format": "png", "annotations": true}}
EOT
}
scene front '{"position": [0, 0.1, 0.42], "look_at": [0, 0.09, 0], "fov_deg": 40}'
scene left '{"position": [-0.25, 0.16, 0.33], "look_at": [0, 0.09, 0], "fov_deg": 40}'
scene high '{"position": [0.18, 0.35, 0.3], "look_at": [0, 0.09, 0], "fov_deg": 40}'

n=$("$bin" render "$work/front.json" --list-frames | sed 's/^1-//')
[ "$n" -ge 20 ] || fail "sequence has $n frames"
half=$((n / 2))

# Determinism: one run vs two runs in reverse order with another thread count.
"$bin" render "$work/front.json" -o "$work/one" --threads 2 --reproducible 2>"$work/one.log" ||
  fail "render: $(tail -1 "$work/one.log")"
grep -q '^annotations: ' "$work/one.log" || fail "no annotation timing line"
"$bin" render "$work/front.json" -o "$work/split" --frames "$((half + 1))-$n" --threads 1 --reproducible 2>/dev/null ||
  fail "second half"
"$bin" render "$work/front.json" -o "$work/split" --frames "1-$half" --threads 1 --reproducible 2>/dev/null ||
  fail "first half"
for f in annotations.coco.json keypoints.csv parts.json; do
  [ -s "$work/one/$f" ] || fail "$f missing"
  cmp -s "$work/one/$f" "$work/split/$f" || fail "$f differs between one run and two"
done

# COCO schema check of every field, bboxes containing the visible keypoints.
python3 - "$work/one" "$n" <<'EOP' || fail "COCO check"
import json, os, sys
folder, n = sys.argv[1], int(sys.argv[2])
d = json.load(open(os.path.join(folder, "annotations.coco.json")))
assert set(d) >= {"info", "images", "annotations", "categories"}, d.keys()
cat, = d["categories"]
assert cat["id"] == 1 and cat["name"] == "hand" and len(cat["keypoints"]) == 21 and len(cat["webxr_joints"]) == 25
assert all(len(e) == 2 and 1 <= e[0] <= 21 and 1 <= e[1] <= 21 for e in cat["skeleton"]) and len(cat["skeleton"]) == 20
images = {im["id"]: im for im in d["images"]}
assert len(images) == n == len(d["annotations"]), (len(images), n)
for im in d["images"]:
    assert set(im) == {"id", "file_name", "width", "height"} and im["width"] == 64 and im["height"] == 48
    assert os.path.exists(os.path.join(folder, im["file_name"])), im["file_name"]
ids = set()
for a in d["annotations"]:
    assert a["id"] not in ids; ids.add(a["id"])
    assert a["image_id"] in images and a["category_id"] == 1 and a["iscrowd"] == 0
    kp = a["keypoints"]; assert len(kp) == 63
    assert a["num_keypoints"] == sum(1 for i in range(21) if kp[3 * i + 2] > 0)
    x, y, w, h = a["bbox"]; assert w >= 0 and h >= 0
    assert isinstance(a["area"], int) and a["area"] >= 0
    for i in range(21):
        u, v, vis = kp[3 * i:3 * i + 3]
        assert vis in (0, 1, 2)
        if vis == 0: assert u == 0 and v == 0
        else: assert x - 1e-6 <= u <= x + w + 1e-6 and y - 1e-6 <= v <= y + h + 1e-6, (a["id"], i, u, v, a["bbox"])
    assert len(a["visibility"]) == 21 and set(a["visibility"]) <= {"visible", "occluded", "outside"}
    assert len(a["keypoints_3d_camera"]) == len(a["keypoints_3d_world"]) == 21
    c = a["camera"]; assert set(c) == {"fx", "fy", "cx", "cy", "world_to_camera"} and len(c["world_to_camera"]) == 3
    # K [R | t] reprojects the world keypoints onto the 2-D ones (stored at 1e-4 px / 1e-7 m).
    for i in range(21):
        X = a["keypoints_3d_world"][i]
        Xc = [sum(c["world_to_camera"][r][k] * X[k] for k in range(3)) + c["world_to_camera"][r][3] for r in range(3)]
        assert all(abs(Xc[r] - a["keypoints_3d_camera"][i][r]) < 1e-6 for r in range(3))
        if kp[3 * i + 2] > 0:
            assert abs(c["fx"] * Xc[0] / Xc[2] + c["cx"] - kp[3 * i]) < 0.01
            assert abs(c["fy"] * Xc[1] / Xc[2] + c["cy"] - kp[3 * i + 1]) < 0.01
    assert a["handedness"] == "left"  # models/hand-bones.glb is geometrically a left hand
    g = a["gesture"]; assert g["state"] in ("held", "moving") and 0 <= g["progress"] <= 1
    assert len(a["webxr"]["keypoints_2d"]) == 25
parts = json.load(open(os.path.join(folder, "parts.json")))
assert len(parts["ids"]) == 26 and parts["ids"][1]["joint"] == "wrist"
EOP

# Round trip through the decoder on held frames, three cameras.
total=0 right=0
for cam in front left high; do
  if [ "$cam" != front ]; then
    "$bin" render "$work/$cam.json" -o "$work/$cam" --threads 2 --reproducible 2>/dev/null || fail "render $cam"
  else
    cp -r "$work/one" "$work/front"
  fi
  "$bin" decode "$work/$cam/keypoints.csv" --static --aspect 64/48 -o "$work/$cam.decoded.csv" 2>"$work/decode.log" ||
    fail "decode $cam: $(tail -1 "$work/decode.log")"
  read -r t r < <(python3 - "$work/$cam.decoded.csv" <<'EOP'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
held = [r for r in rows if r["held"] == "yes"]
print(len(held), sum(r["label"] == r["gesture"] for r in held))
EOP
)
  echo "round trip $cam: $r of $t held frames decoded as rendered"
  total=$((total + t)) right=$((right + r))
done
[ "$total" -gt 0 ] || fail "no held frames"
echo "round trip: $right of $total held frames ($((100 * right / total)) %)"
[ $((100 * right)) -ge $((80 * total)) ] || fail "round trip rate below 80 %"

# Round trip under random cameras (the dataset preset's camera, hand scale, wrist and proportion ranges):
# held frames of every library gesture. A 2-D decoding measure: the rate is printed, 80 % required (the
# decoding library has no one-relaxed / one-pointing, which decode as "one", about 13 % of the frames).
cat >"$work/random.json" <<EOT
{"hand": "$M/hand-bones.glb", "gestures": "$M/gestures.json", "decoding": "$M/decoding.json",
 "dataset": {"frames": 130, "seed": 21, "gestures": [$gestures], "moving_fraction": 0},
 "randomize": {"seed": 21, "camera": {"target": [0, 0.09, 0], "distance_m": [0.32, 0.55], "azimuth_deg": [-75, 75],
                                      "elevation_deg": [0, 60], "roll_deg": [-30, 30], "fov_deg": [30, 40]},
               "hand_scale": [0.9, 1.1], "wrist_deg": [-15, 15],
               "proportions": {"palm": [0.94, 1.06], "fingers": [0.92, 1.08], "segments": [0.96, 1.04]}},
 "render": {"resolution": [48, 48], "spp": 1, "max_depth": 1, "seed": 3, "shutter": 0},
 "output": {"name": "hand.####", "format": "png", "annotations": true, "labels": false}}
EOT
"$bin" render "$work/random.json" -o "$work/random" --threads 2 --reproducible 2>/dev/null || fail "render random cameras"
"$bin" decode "$work/random/keypoints.csv" --static --aspect 1/1 -o "$work/random.decoded.csv" 2>"$work/decode.log" ||
  fail "decode random: $(tail -1 "$work/decode.log")"
python3 - "$work/random.decoded.csv" "$M/gestures.json" <<'EOP' || fail "random-camera round trip"
import csv, json, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["held"] == "yes"]
names = [g["name"] for g in json.load(open(sys.argv[2]))["gestures"]]
per = {n: [0, 0] for n in names}
for r in rows:
    per[r["gesture"]][0] += 1
    per[r["gesture"]][1] += r["label"] == r["gesture"]
right = sum(v[1] for v in per.values())
print("round trip, random cameras: %d of %d held frames (%.1f %%); %s" % (right, len(rows), 100.0 * right / len(rows),
      ", ".join("%s %d/%d" % (n, v[1], v[0]) for n, v in per.items())))
assert all(v[0] > 0 for v in per.values()), "a gesture was never drawn"
assert 100 * right >= 80 * len(rows)
EOP

# Bad input: one line, exit 2, nothing written.
sed 's/"annotations": true/"annotations": "yes"/' "$work/front.json" >"$work/bad.json"
"$bin" render "$work/bad.json" -o "$work/bad-out" >"$work/bad.log" 2>&1
rc=$?
[ $rc -eq 2 ] || fail "bad annotations: exit $rc"
[ "$(wc -l <"$work/bad.log")" -eq 1 ] || fail "bad annotations: $(cat "$work/bad.log")"
grep -q 'bad.json.*/output/annotations' "$work/bad.log" || fail "bad annotations message: $(cat "$work/bad.log")"
[ ! -e "$work/bad-out" ] || fail "bad annotations: output written"
echo "ok"
