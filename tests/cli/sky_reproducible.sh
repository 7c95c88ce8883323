#!/usr/bin/env bash
# cli.sky_reproducible: tools/make_sky with default parameters regenerates the committed models/sky-sun.exr
# (the hdri benchmark preset's light) byte for byte, and other parameters change the bytes. The map's
# physics (sun irradiance and direction) is checked by tests/tools/sky_map_test.cpp.
# Args: $1 gesturetrace binary (unused), $2 source dir, $3 build dir.
set -euo pipefail
src="$2"
build="$3"
tool="$build/tools/make_sky"
out="$build/cli-sky"
[ -x "$tool" ] || { echo "missing $tool"; exit 1; }
rm -rf "$out"
mkdir -p "$out"
"$tool" -o "$out/sky-sun.exr"
cmp "$out/sky-sun.exr" "$src/models/sky-sun.exr" ||
  { echo "FAIL: regenerated sky-sun.exr differs from models/sky-sun.exr (run: $tool -o models/sky-sun.exr)"; exit 1; }
"$tool" -o "$out/low-sun.exr" --sun-elevation-deg 10
if cmp -s "$out/low-sun.exr" "$out/sky-sun.exr"; then echo "FAIL: --sun-elevation-deg had no effect"; exit 1; fi
echo "PASS"
