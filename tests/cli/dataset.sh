#!/usr/bin/env bash
# The dataset preset (issue 15, docs/training-data.md) at a tiny size: scenes/dataset.json rendered at
# 32x32 as one run and as three chunks in another order with another thread count gives byte-identical
# frames and merged annotations; a frame's gesture and camera do not depend on the range it was rendered
# in; training crops (output.crop) are chunking-independent and hold every joint; bad randomize/dataset
# sections (reversed range, negative count, unknown key, value outside its domain, empty environment
# folder, crop size 0) give one line naming the field, exit 2 and write nothing.
#   tests/cli/dataset.sh GESTURETRACE SOURCE_DIR BUILD_DIR
set -uo pipefail
bin=$1 src=$2
work=$(mktemp -d /tmp/gt-dataset.XXXXXX)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
scene=$src/scenes/dataset.json
args=(--resolution 32x32 --spp 1 --reproducible)

"$bin" render "$scene" -o "$work/one" "${args[@]}" --frames 1-12 --threads 2 2>"$work/one.log" || fail "render: $(tail -1 "$work/one.log")"
for r in 9-12 1-4 5-8; do
  "$bin" render "$scene" -o "$work/split" "${args[@]}" --frames "$r" --threads 1 2>"$work/split.log" ||
    fail "render $r: $(tail -1 "$work/split.log")"
done
[ "$(ls "$work/one" | grep -c '^hand\.[0-9]*\.png$')" -eq 12 ] || fail "frames missing"
for f in $(cd "$work/one" && ls hand.*.png) annotations.coco.json keypoints.csv parts.json labels.csv; do
  cmp -s "$work/one/$f" "$work/split/$f" || fail "$f differs between one run and three chunks"
done
# The frames differ from each other (random cameras and gestures): no two PNGs are the same.
[ "$(cd "$work/one" && md5sum hand.*.png | cut -d' ' -f1 | sort -u | wc -l)" -eq 12 ] || fail "repeated frames"
python3 - "$work/one/annotations.coco.json" <<'EOP' || fail "annotation check"
import json, sys
d = json.load(open(sys.argv[1]))
cams = {json.dumps(a["camera"]["world_to_camera"]) for a in d["annotations"]}
assert len(cams) == 12, len(cams)  # a camera per frame
states = {a["gesture"]["state"] for a in d["annotations"]}
assert states == {"held", "moving"}, states
EOP

# Keypoints sit on the rendered skin: every visible keypoint of the skin preset within 1.5 px of the
# bone-id mask's box (its skin posed on each frame's own renderer; the thin bones of the bone preset are
# missed by pixel centres at these sizes, so it is not checked here).
sed -e "s#\.\./models/#$src/models/#g" "$src/scenes/dataset-skin.json" >"$work/skin.json"
"$bin" render "$work/skin.json" -o "$work/skin" --resolution 48x48 --spp 1 --reproducible --frames 1-6 --threads 2 \
  2>"$work/skin.log" || fail "skin render: $(tail -1 "$work/skin.log")"
for d in skin; do
  python3 - "$work/$d/annotations.coco.json" <<'EOP' || fail "$d: a visible keypoint off the hand's mask"
import json, sys
for a in json.load(open(sys.argv[1]))["annotations"]:
    x, y, w, h = a["bbox_mask"]
    kp = a["keypoints"]
    for i in range(21):
        if kp[3 * i + 2] == 2:
            u, v = kp[3 * i], kp[3 * i + 1]
            assert x - 1.5 <= u <= x + w + 1.5 and y - 1.5 <= v <= y + h + 1.5, (a["image_id"], i, u, v, a["bbox_mask"])
EOP
done

# Training crops (output.crop): 48 x 48 windows around the hand of the 256 x 256 frame, the same bytes in
# one run and in two chunks; every joint inside its crop (the margin), K moved with the window.
sed -e 's/"annotations": true/"annotations": true, "crop": {"size": 48, "margin": 0.25}/' \
    -e "s#\.\./models/#$src/models/#g" "$scene" >"$work/crop.json"
"$bin" render "$work/crop.json" -o "$work/crop" --resolution 256x256 --spp 1 --reproducible --frames 1-6 --threads 2 \
  2>"$work/crop.log" || fail "crop render: $(tail -1 "$work/crop.log")"
for r in 4-6 1-3; do
  "$bin" render "$work/crop.json" -o "$work/crop-split" --resolution 256x256 --spp 1 --reproducible --frames "$r" \
    --threads 1 2>"$work/crop.log" || fail "crop render $r: $(tail -1 "$work/crop.log")"
done
for f in $(cd "$work/crop" && ls hand.*.png) annotations.coco.json keypoints.csv; do
  cmp -s "$work/crop/$f" "$work/crop-split/$f" || fail "crop: $f differs between one run and two chunks"
done
python3 - "$work/crop/annotations.coco.json" "$work/one/annotations.coco.json" <<'EOP' || fail "crop check"
import json, sys
crop = json.load(open(sys.argv[1]))
assert all(i["width"] == 48 and i["height"] == 48 for i in crop["images"])
for a in crop["annotations"]:
    kp = a["keypoints"]
    assert all(kp[3 * i + 2] > 0 for i in range(21)), "a joint outside its crop"
    assert all(0 <= kp[3 * i] <= 48 and 0 <= kp[3 * i + 1] <= 48 for i in range(21))
    c = a["camera"]
    assert c["fx"] > 48 and c["fx"] == c["fy"], c   # a window of the 256 px frame, magnified
    assert c["cx"] != 24 or c["cy"] != 24           # the principal point moves with the window
print("crop: 6 frames of 48 x 48, every joint inside, K moved")
EOP
[ "$(python3 -c "import struct,sys; d=open(sys.argv[1],'rb').read(24); print(struct.unpack('>II', d[16:24]))" "$work/crop/hand.00001.png")" = "(48, 48)" ] ||
  fail "crop PNG is not 48 x 48"

bad() {  # bad NAME SED-EXPRESSION FIELD: the preset with one edit, its model paths made absolute
  local file="$work/$1.json"
  sed -e "$2" -e "s#\.\./models/#$src/models/#g" "$scene" >"$file"
  "$bin" render "$file" -o "$work/bad-$1" --resolution 16x16 --spp 1 >"$work/$1.log" 2>&1
  local rc=$?
  [ $rc -eq 2 ] || fail "$1: exit $rc ($(cat "$work/$1.log"))"
  [ "$(wc -l <"$work/$1.log")" -eq 1 ] || fail "$1: $(cat "$work/$1.log")"
  grep -q -- "$3" "$work/$1.log" || fail "$1: message lacks $3: $(cat "$work/$1.log")"
  [ ! -e "$work/bad-$1" ] || fail "$1: output written"
}
bad reversed 's/"distance_m": \[0.32, 0.55\]/"distance_m": [0.55, 0.32]/' '/randomize/camera/distance_m'
bad negative 's/"frames": 10000/"frames": -5/' '/dataset/frames'
bad unknown 's/"hand_scale"/"hand_scael"/' 'hand_scael'
bad unknown-dataset 's/"moving_fraction"/"moving_share"/' 'moving_share'
mkdir -p "$work/no-maps"
bad empty-env "s#\.\./models/environments#$work/no-maps#" '/randomize/environment/folder'
bad reversed-temperature 's/"temperature_k": \[2700, 7500\]/"temperature_k": [7500, 2700]/' '/randomize/lights/temperature_k'
bad proportion-domain 's/"palm": \[0.94, 1.06\]/"palm": [0.5, 1.06]/' '/randomize/proportions/palm/0'
bad unknown-material 's/"roughness": \[0.35, 0.75\]/"roughnes": [0.35, 0.75]/' 'roughnes'
bad crop-size 's/"annotations": true/"annotations": true, "crop": {"size": 0}/' '/output/crop/size'
echo ok
