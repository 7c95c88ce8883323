#!/usr/bin/env bash
# Golden images: re-renders the frames of the table in tools/update-goldens.sh (one table for both) and
# compares each with tests/golden/<scene>/ by Cycles' rule (compare_images --fail 0.016 --failpercent 1;
# motion blur 0.032), plus labels.csv byte for byte (the decoder's labels are deterministic).
# On failure the diff images land in <build>/golden-diff/<scene>/. Update: tools/update-goldens.sh.
# Args: $1 gesturetrace binary, $2 source dir, $3 build dir.
set -u
bin=$1 src=$2 build=$3
compare="$build/tools/compare_images"
[ -x "$compare" ] || { echo "golden_images: $compare not built (GT_BUILD_TOOLS=ON)"; exit 77; }
eval "$(sed -n '/^GOLDENS=(/,/^)/p' "$src/tools/update-goldens.sh")"
out="$build/golden-out"
diffs="$build/golden-diff"
rm -rf "$out" "$diffs"
fail=0 checked=0
for row in "${GOLDENS[@]}"; do
  read -r scene frames spp extra <<<"$row"
  golden="$src/tests/golden/$scene"
  if [ ! -d "$golden" ]; then echo "FAIL: $golden missing (run tools/update-goldens.sh)"; fail=1; continue; fi
  # shellcheck disable=SC2086
  if ! "$bin" render "$src/scenes/$scene.json" --frames "$frames" --spp "$spp" -o "$out/$scene" $extra 2>"$out.$scene.log"; then
    echo "FAIL: rendering $scene:"; cat "$out.$scene.log"; fail=1; continue
  fi
  thresh=0.016
  [ "$scene" = motion-blur ] && thresh=0.032
  for ref in "$golden"/*.png "$golden"/*.exr; do
    [ -e "$ref" ] || continue
    name=$(basename "$ref")
    mkdir -p "$diffs/$scene"
    if "$compare" "$out/$scene/$name" "$ref" --fail "$thresh" --failpercent 1 --diff "$diffs/$scene/$name.diff.png"; then
      echo "ok: $scene/$name"
    else
      echo "FAIL: $scene/$name differs from its golden (diff: $diffs/$scene/$name.diff.png)"; fail=1
    fi
    checked=$((checked + 1))
  done
  if ! cmp -s "$out/$scene/labels.csv" "$golden/labels.csv"; then
    echo "FAIL: $scene/labels.csv differs:"; diff "$golden/labels.csv" "$out/$scene/labels.csv" | head -20; fail=1
  fi
done
[ "$checked" -gt 0 ] || { echo "FAIL: no golden images compared"; fail=1; }
[ "$fail" = 0 ] && echo "golden_images: $checked images match" 
exit "$fail"
