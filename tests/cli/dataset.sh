#!/usr/bin/env bash
# The dataset preset (issue 15, docs/training-data.md) at a tiny size: scenes/dataset.json rendered at
# 32x32 as one run and as three chunks in another order with another thread count gives byte-identical
# frames and merged annotations; a frame's gesture and camera do not depend on the range it was rendered
# in; bad randomize/dataset sections (reversed range, negative count, unknown key) give one line naming
# the field, exit 2 and write nothing.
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
echo ok
