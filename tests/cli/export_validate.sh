#!/usr/bin/env bash
# cli.export_validate: `gesturetrace export` writes a GLB that the Khronos glTF validator accepts with no
# errors (issue 5), with one animation of 25 LINEAR rotation channels and a key per frame; a bad scene
# exits 2. Args: $1 gesturetrace binary, $2 source dir, $3 build dir. Skips (77) without the hand model
# or without the validator (tools/validate-gltf.sh installs npm gltf-validator into a cache); with
# GT_REQUIRE_VALIDATOR=1 a missing validator fails the test instead.
set -euo pipefail
gt="$1"; src="$2"; build="$3"
[[ -f "$src/models/hand-bones.glb" ]] || { echo "skip: models/hand-bones.glb not generated yet"; exit 77; }
unavailable() {
  [[ "${GT_REQUIRE_VALIDATOR:-0}" = 1 ]] && { echo "FAIL: $* (GT_REQUIRE_VALIDATOR=1)"; exit 1; }
  echo "skip: $*"; exit 77
}
command -v node >/dev/null || unavailable "node not installed"
tmp="$(mktemp -d "$build/export-validate.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT

for scene in counting benchmark; do
  [[ -f "$src/scenes/$scene.json" ]] || continue
  glb="$tmp/$scene.glb"
  "$gt" export "$src/scenes/$scene.json" -o "$glb"
  # Khronos validator (tools/validate-gltf.sh; --strict: warnings fail too); 77 = validator unavailable.
  set +e
  "$src/tools/validate-gltf.sh" --strict "$glb"
  rc=$?
  set -e
  [[ $rc -eq 77 ]] && unavailable "glTF validator unavailable"
  [[ $rc -eq 0 ]] || { echo "validator reported errors or warnings for $scene"; exit 1; }
  node - "$glb" "$src/scenes/$scene.json" <<'EOF'
const [glb, scenePath] = process.argv.slice(2);
const fs = require('fs');
const bytes = new Uint8Array(fs.readFileSync(glb));
{
  // Structure: one animation, a rotation channel per joint, one key per frame.
  const len = new DataView(bytes.buffer).getUint32(12, true);
  const doc = JSON.parse(Buffer.from(bytes.slice(20, 20 + len)).toString());
  const anim = doc.animations[0];
  const frames = doc.scenes[0].extras.gesturetrace.frame_end;
  const bad = [];
  if (doc.animations.length !== 1) bad.push('expected one animation');
  if (anim.channels.length !== 25 || anim.channels.some((c) => c.target.path !== 'rotation')) bad.push('expected 25 rotation channels');
  if (anim.samplers.some((s) => (s.interpolation || 'LINEAR') !== 'LINEAR')) bad.push('expected LINEAR samplers');
  if (doc.accessors[anim.samplers[0].input].count !== frames) bad.push('expected one key per frame');
  const arrivals = anim.extras.markers.filter((m) => m.event === 'arrive').length;
  const steps = JSON.parse(fs.readFileSync(scenePath)).sequence.gestures.length;
  if (arrivals !== steps) bad.push(`expected ${steps} arrive markers, got ${arrivals}`);
  for (const b of bad) console.log('  structure: ' + b);
  process.exit(bad.length === 0 ? 0 : 1);
}
EOF
done

# Blender's own glTF importer replays the same motion: joint world positions within 1 mm of
# `gesturetrace motion --csv` (tools/cycles_render.py --import-check), when Blender is installed.
if command -v blender >/dev/null && [[ -f "$tmp/benchmark.glb" ]]; then
  "$gt" motion "$src/scenes/benchmark.json" --csv "$tmp/motion.csv"
  blender -b --factory-startup -noaudio -P "$src/tools/cycles_render.py" -- --import-check "$tmp/benchmark.glb" \
    --csv "$tmp/motion.csv" --tolerance 1e-3 >"$tmp/blender.txt" 2>&1 || { cat "$tmp/blender.txt"; exit 1; }
  grep IMPORT-CHECK "$tmp/blender.txt"
fi

# The skinned hand (issue 13): the export keeps the glTF skin and its joints; the validator accepts it and
# Blender's importer, which makes the joints bones of an armature, poses them where `gesturetrace motion`
# puts them, every frame.
if [[ -f "$src/models/hand-skin.glb" && -f "$src/scenes/skin-counting.json" ]]; then
  "$gt" export "$src/scenes/skin-counting.json" -o "$tmp/skin.glb"
  set +e
  "$src/tools/validate-gltf.sh" --strict "$tmp/skin.glb"
  rc=$?
  set -e
  [[ $rc -eq 0 ]] || { echo "validator reported errors or warnings for skin-counting (rc $rc)"; exit 1; }
  node -e 'const b=require("fs").readFileSync(process.argv[1]); const n=b.readUInt32LE(12);
    const d=JSON.parse(b.subarray(20,20+n)); const s=(d.skins||[])[0];
    if(!s||s.joints.length<25){console.log("skin export: no skin with the 25 joints");process.exit(1)}' "$tmp/skin.glb"
  if command -v blender >/dev/null; then
    "$gt" motion "$src/scenes/skin-counting.json" --csv "$tmp/skin-motion.csv"
    blender -b --factory-startup -noaudio -P "$src/tools/cycles_render.py" -- --import-check "$tmp/skin.glb" \
      --csv "$tmp/skin-motion.csv" --tolerance 1e-3 >"$tmp/blender-skin.txt" 2>&1 ||
      { cat "$tmp/blender-skin.txt"; exit 1; }
    grep IMPORT-CHECK "$tmp/blender-skin.txt"
    grep -q '"bones": 25' "$tmp/blender-skin.txt" || { echo "skin export: Blender did not import the joints as bones"; exit 1; }
  fi
fi

# A scene error is an input error (exit 2) naming the field, and leaves no output file.
printf '{"hand": "%s/models/hand-bones.glb", "gestures": "%s/models/gestures.json", "sequence": {"gestures": ["no-such-gesture"]}}' \
  "$src" "$src" >"$tmp/bad.json"
set +e
"$gt" export "$tmp/bad.json" -o "$tmp/bad.glb" 2>"$tmp/err.txt"
rc=$?
set -e
[[ $rc -eq 2 ]] || { echo "bad scene: expected exit 2, got $rc"; cat "$tmp/err.txt"; exit 1; }
grep -q '/sequence/gestures/0' "$tmp/err.txt" || { echo "error does not name the field:"; cat "$tmp/err.txt"; exit 1; }
[[ ! -e "$tmp/bad.glb" ]] || { echo "bad scene left an output file"; exit 1; }
echo "export_validate: ok"
