#!/usr/bin/env bash
# cli.webxr_hand: the WebXR generic hand (npm @webxr-input-profiles/assets, MIT; fetched into a cache by
# tools/fetch-webxr-hand.sh, never committed) loads as it is (25 joints flat under an Armature, one
# skinned mesh), is posed by our gesture library and decoded: scenes/webxr-hand.json rendered at frames
# 1 (fist), 20 (one) and 40 (two) gives those labels, the frames differ where the fingers moved, and the
# bone-id AOV names finger joints. Skips loudly (77) when npm or its registry cannot be reached.
# Args: $1 gesturetrace binary, $2 source dir, $3 build dir.
set -uo pipefail
bin=$1 src=$(cd "$2" && pwd) build=$3
glb=$("$src/tools/fetch-webxr-hand.sh" right)
rc=$?
[ "$rc" = 0 ] || exit "$rc"
out="$build/cli-webxr-hand"
rm -rf "$out"
mkdir -p "$out"
sed "s|\"../models/hand-skin.glb\"|\"$glb\"|; s|\"\.\./models/|\"$src/models/|g" "$src/scenes/webxr-hand.json" > "$out/scene.json"
"$bin" render "$out/scene.json" --allow-path "$(dirname "$glb")" --frames 1,20,40 --spp 4 --resolution 160x90 --format png -o "$out/png" --reproducible ||
  { echo "FAIL: rendering the WebXR hand"; exit 1; }
labels=$(cut -d, -f4 "$out/png/labels.csv" | tail -n +2 | tr '\n' ' ')
[ "$labels" = "fist one two " ] || { echo "FAIL: decoded labels '$labels', expected 'fist one two '"; exit 1; }
"$build/tools/compare_images" "$out/png/webxr.0001.png" "$out/png/webxr.0020.png" --fail 0.05 --failpercent 0.2 >/dev/null &&
  { echo "FAIL: frames 1 (fist) and 20 (one) look the same: the skinned mesh did not deform"; exit 1; }
"$bin" render "$out/scene.json" --allow-path "$(dirname "$glb")" --frames 20 --spp 1 --resolution 160x90 --format exr -o "$out/exr" --reproducible || exit 1
# The bone-id AOV of a skinned hand names the dominant joint under each pixel: several joints show.
# (oiiotool prints the uint channel normalised, id / 2^32: distinct values are distinct joints.)
ids=$(oiiotool --dumpdata "$out/exr/webxr.0020.exr" 2>/dev/null | awk '/Pixel/ && $NF + 0 > 0 {print $NF}' | sort -u | wc -l)
[ "$ids" -ge 3 ] || { echo "FAIL: the bone-id AOV shows $ids joints on the skinned hand, expected several"; exit 1; }
echo "webxr_hand: labels $labels; bone-id AOV: $ids distinct joints"
exit 0
