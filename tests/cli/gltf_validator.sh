#!/usr/bin/env bash
# cli.gltf_validator: the Khronos glTF-Validator finds no errors and no warnings in the committed
# models/hand-bones.glb and models/backdrop.glb, and does report a truncated GLB (so this test can fail).
# Exits 77 (ctest skip) only when node/npm are unavailable and cannot be installed (with
# GT_REQUIRE_VALIDATOR=1 tools/validate-gltf.sh fails instead).
# Args: $1 gesturetrace binary (unused), $2 source dir, $3 build dir.
set -uo pipefail
src="$2"
build="$3"
validate="$src/tools/validate-gltf.sh"

bash "$validate" --strict "$src/models/hand-bones.glb" "$src/models/backdrop.glb"
rc=$?
[ $rc -eq 77 ] && exit 77
[ $rc -eq 0 ] || { echo "FAIL: validator reported errors or warnings (exit $rc)"; exit 1; }

mkdir -p "$build/cli-gltf-validator"
broken="$build/cli-gltf-validator/truncated.glb"
head -c 4000 "$src/models/hand-bones.glb" > "$broken"
bash "$validate" "$broken" > "$build/cli-gltf-validator/truncated.txt" 2>&1
rc=$?
[ $rc -eq 1 ] || { echo "FAIL: truncated GLB not reported as an error (exit $rc)"; cat "$build/cli-gltf-validator/truncated.txt"; exit 1; }
echo "PASS"
