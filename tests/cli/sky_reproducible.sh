#!/usr/bin/env bash
# cli.sky_reproducible: tools/make_sky with default parameters regenerates the committed models/sky-sun.exr
# (the hdri benchmark preset's light) and the three maps of models/environments/ byte for byte, and other parameters change the bytes. The map's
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
# The data-set preset's environment folder (scenes/dataset.json randomize.environment; docs/training-data.md).
"$tool" -o "$out/sky-noon.exr" --width 256 --sun-elevation-deg 60 --sun-azimuth-deg 30
expect_committed "$out/sky-noon.exr" "$src" models/environments/sky-noon.exr
"$tool" -o "$out/sky-low-sun.exr" --width 256 --sun-elevation-deg 10 --sun-azimuth-deg 200 --sky-horizon 1.2,0.8,0.5
expect_committed "$out/sky-low-sun.exr" "$src" models/environments/sky-low-sun.exr
"$tool" -o "$out/overcast.exr" --width 256 --sun-irradiance 0 --sky-zenith 0.9,0.92,0.95 --sky-horizon 1.0,1.0,1.0
expect_committed "$out/overcast.exr" "$src" models/environments/overcast.exr
echo "PASS"
