#!/usr/bin/env bash
# Re-renders the golden frames under tests/golden/<scene>/ with the real renderer, so reviewed changes
# to the look become the new reference (Cycles/Mitsuba practice: one command regenerates references).
# Usage: tools/update-goldens.sh [--build DIR] [--only SCENE] [--dry-run]
#   --build DIR   build folder holding the gesturetrace binary (default: build)
#   --only SCENE  regenerate one scene of the table
#   --dry-run     print the commands, render nothing
# Each scene renders into tests/golden/.<scene>.new first and replaces tests/golden/<scene> only if the
# render succeeded, so a failed run keeps the old goldens. Review with `git diff --stat tests/golden`
# and build/tools/compare_images before committing.
#
# The golden table: one row per scene. Keep frames few and images small: golden tests must stay fast.
# Goldens are PNG through the plain "srgb" view (Cycles tests likewise use the Standard view) so the
# compare metric works on display values; --reproducible drops wall-clock metadata (byte-stable files).
#   scene        frames    spp  extra arguments to `gesturetrace render`
GOLDENS=(
  "counting     1,20,40   16   --format png --view srgb --resolution 320x180 --reproducible"
  "motion-blur  1,8       16   --format png --view srgb --resolution 320x180 --reproducible"
  "dof-closeup  1         16   --format png --view srgb --resolution 320x180 --reproducible"
  "skin-counting 1,20     16   --format png --view srgb --resolution 320x180 --reproducible"
)
# Frames cover a held pose, mid-transition and a decoder snapshot. Tests compare with
# build/tools/compare_images TEST GOLDEN --fail 0.016 --failpercent 1 (motion-blur: --fail 0.032, as
# Cycles' motion blur folder), writing a diff PNG on failure (see docs/output.md).

set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="build"
only=""
dry=0
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build) build="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --dry-run) dry=1; shift ;;
    -h|--help) sed -n '2,11p' "$0"; exit 0 ;;
    *) echo "update-goldens.sh: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
cd "$here"
bin="$build/gesturetrace"
if [[ $dry -eq 0 && ! -x "$bin" ]]; then
  echo "update-goldens.sh: $bin not found; build first (cmake --build $build) or pass --build DIR" >&2
  exit 2
fi

found=0
for row in "${GOLDENS[@]}"; do
  read -r scene frames spp extra <<<"$row"
  [[ -n "$only" && "$scene" != "$only" ]] && continue
  found=1
  if [[ ! -f "scenes/$scene.json" ]]; then
    echo "update-goldens.sh: scenes/$scene.json does not exist (edit the table in $0)" >&2
    exit 2
  fi
  new="tests/golden/.$scene.new"
  # shellcheck disable=SC2086  # extra is a word list on purpose
  cmd=("$bin" render "scenes/$scene.json" --frames "$frames" --spp "$spp" -o "$new" ${extra:-})
  echo "+ ${cmd[*]}"
  [[ $dry -eq 1 ]] && continue
  rm -rf "$new"
  mkdir -p tests/golden
  if ! "${cmd[@]}"; then
    rm -rf "$new"
    echo "update-goldens.sh: rendering $scene failed; tests/golden/$scene left unchanged" >&2
    exit 1
  fi
  rm -rf "tests/golden/$scene"
  mv "$new" "tests/golden/$scene"
  echo "updated tests/golden/$scene"
done
if [[ $found -eq 0 ]]; then
  echo "update-goldens.sh: no scene \"$only\" in the table" >&2
  exit 2
fi
