#!/usr/bin/env bash
# cli.hand_model_reproducible: make_hand_model with default parameters regenerates the committed
# models/hand-bones.glb, models/hand-skin.glb (--skin) and models/backdrop.glb byte for byte, and its pose check (fist, thumb tuck,
# OK pinch within 15 mm, own FK == gt::Skeleton) passes for both hands.
# Args: $1 gesturetrace binary (unused), $2 source dir, $3 build dir.
set -euo pipefail
src="$2"
source "$src/tests/support/reproducible.sh"
reproducible_setup "$3" make_hand_model cli-hand-model

"$tool" -o "$out/hand-bones.glb" --check-poses
expect_committed "$out/hand-bones.glb" "$src" models/hand-bones.glb
"$tool" --skin -o "$out/hand-skin.glb"
expect_committed "$out/hand-skin.glb" "$src" models/hand-skin.glb --skin
"$tool" --backdrop -o "$out/backdrop.glb"
expect_committed "$out/backdrop.glb" "$src" models/backdrop.glb --backdrop

# Other parameters: deterministic too, and actually different from the default.
"$tool" --hand-length-mm 175 --hand-breadth-mm 78 --handedness left -o "$out/left-a.glb" --check-poses
"$tool" --hand-length-mm 175 --hand-breadth-mm 78 --handedness left -o "$out/left-b.glb"
cmp "$out/left-a.glb" "$out/left-b.glb" || { echo "FAIL: two runs with equal parameters differ"; exit 1; }
expect_differs "$out/left-a.glb" "$out/hand-bones.glb" "--hand-length-mm/--hand-breadth-mm/--handedness"
# The parameters used are recorded in asset.extras.
grep -aq '"hand_length_mm":175' "$out/left-a.glb" || { echo "FAIL: asset.extras lacks hand_length_mm 175"; exit 1; }
grep -aq '"handedness":"left"' "$out/left-a.glb" || { echo "FAIL: asset.extras lacks handedness left"; exit 1; }
[ ! -e "$out/hand-bones.glb.tmp" ] || { echo "FAIL: temp file left behind"; exit 1; }
echo "PASS"
