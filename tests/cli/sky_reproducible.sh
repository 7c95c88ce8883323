#!/usr/bin/env bash
# cli.sky_reproducible: tools/make_sky with default parameters regenerates the committed models/sky-sun.exr
# (the hdri benchmark preset's light) byte for byte, and other parameters change the bytes. The map's
# physics (sun irradiance and direction) is checked by tests/tools/sky_map_test.cpp.
# Args: $1 gesturetrace binary (unused), $2 source dir, $3 build dir.
set -euo pipefail
src="$2"
source "$src/tests/support/reproducible.sh"
reproducible_setup "$3" make_sky cli-sky
"$tool" -o "$out/sky-sun.exr"
expect_committed "$out/sky-sun.exr" "$src" models/sky-sun.exr
"$tool" -o "$out/low-sun.exr" --sun-elevation-deg 10
expect_differs "$out/low-sun.exr" "$out/sky-sun.exr" --sun-elevation-deg
echo "PASS"
