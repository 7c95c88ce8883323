#!/usr/bin/env bash
# cli.cycles_env_orientation: the Cycles comparison (tools/cycles_render.py) turns a lat-long environment map
# the way gesturetrace does: a map of eight 0/1-coloured cells seen along twelve directions at two map
# rotations shows in Cycles the cell that gesturetrace's lookup picks (the hdri preset compared a sky turned
# 180 degrees before this test). Args: $1 gesturetrace binary (unused), $2 source dir, $3 build dir.
# Skips (77) without Blender (tools/bootstrap.sh --tests installs it).
set -euo pipefail
src="$2"
command -v blender >/dev/null || { echo "skip: blender not installed"; exit 77; }
out="$3/cli-env-orientation.txt"
blender -b --factory-startup -noaudio -P "$src/tools/cycles_render.py" -- --env-orientation-check >"$out" 2>&1 ||
  { grep -E "ENV-ORIENTATION|Error" "$out" || tail -20 "$out"; echo "FAIL: Cycles turns the map differently"; exit 1; }
grep ENV-ORIENTATION "$out"
grep -q '"checked": 12, "failures": \[\]' "$out" || { echo "FAIL: not every direction was checked"; exit 1; }
echo "PASS"
