#!/usr/bin/env bash
# `render --denoise` / `--denoise-features` and `gesturetrace denoise FOLDER` (issue 14, docs/denoising.md):
# bad folders (no feature layers, mismatched sizes, a frame missing under --temporal) exit 2 with one
# line naming the file and layer/field and write nothing; a good folder gives denoised EXR (with the
# raw beauty as layer noisy, AOVs unchanged) and PNG frames, byte-identical for any thread count, and
# --skip-existing resumes to the same bytes.
#   tests/cli/denoise_folder.sh GESTURETRACE SOURCE_DIR BUILD_DIR
set -uo pipefail
bin=$1 src=$(cd "$2" && pwd)
command -v oiiotool >/dev/null || { echo "SKIP: oiiotool not installed"; exit 77; }
W=$(mktemp -d /tmp/gt-denoise.XXXXXX)
trap 'rm -rf "$W"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
scene=$src/scenes/counting.json
small=(--resolution 64x36 --spp 4 --reproducible --format exr)

# The shipped scene denoises by default (output.denoise); --no-denoise gives the raw frames.
grep -q '"denoise": true' "$scene" || fail "scenes/counting.json does not denoise by default"
"$bin" render "$scene" -o "$W/feat" --frames 1-3 "${small[@]}" --no-denoise --denoise-features >/dev/null 2>&1 ||
  fail "render --no-denoise --denoise-features"
"$bin" render "$scene" -o "$W/plain" --frames 1 "${small[@]}" --no-denoise >/dev/null 2>&1 || fail "plain render"
"$bin" render "$scene" -o "$W/den" --frames 1 "${small[@]}" >/dev/null 2>&1 || fail "render (scene's output.denoise)"
"$bin" render "$scene" -o "$W/both" --frames 1 "${small[@]}" --denoise --no-denoise >/dev/null 2>&1 &&
  fail "--denoise with --no-denoise accepted"

# The feature layers exist only when asked for; a raw file has none (and is what it was).
oiiotool --info -v "$W/feat/counting.0001.exr" | grep -q "colorA.R" || fail "no colorA layer with --denoise-features"
oiiotool --info -v "$W/plain/counting.0001.exr" | grep -qE "colorA|noisy" && fail "default EXR has denoiser layers"
# render --denoise: noisy layer = the beauty of the same render without denoising (a --denoise-features
# render: half buffers change which samples are taken, so not the default render's); AOVs identical;
# beauty changed.
info=$(oiiotool --info -v "$W/den/counting.0001.exr")
grep -q "noisy.R" <<<"$info" || fail "render --denoise wrote no noisy layer"
grep -q "gt:denoised: 1" <<<"$info" || fail "render --denoise: no gt:denoised attribute"
oiiotool "$W/den/counting.0001.exr" --ch noisy.R,noisy.G,noisy.B --chnames R,G,B \
  "$W/feat/counting.0001.exr" --ch R,G,B --diff --fail 0 >/dev/null 2>&1 || fail "noisy layer differs from the raw beauty"
for ch in Z N.X albedo.G boneid.id colorA.R NB.Y; do
  oiiotool "$W/den/counting.0001.exr" --ch "$ch" "$W/feat/counting.0001.exr" --ch "$ch" --diff --fail 0 >/dev/null 2>&1 ||
    fail "AOV $ch changed by --denoise"
done
oiiotool "$W/den/counting.0001.exr" --ch R,G,B "$W/feat/counting.0001.exr" --ch R,G,B --diff --fail 0 >/dev/null 2>&1 &&
  fail "render --denoise left the beauty unchanged"

# expect_bad NAME FRAGMENT... -- ARGS: exit 2, exactly one stderr line containing every fragment,
# and no output folder content.
expect_bad() {
  local name=$1; shift
  local frags=()
  while [ "$1" != "--" ]; do frags+=("$1"); shift; done
  shift
  local out="$W/out-$name"
  "$bin" denoise "$@" -o "$out" >"$W/stdout" 2>"$W/stderr"
  local rc=$?
  [ $rc -eq 2 ] || fail "$name: exit $rc, expected 2 ($(head -c 300 "$W/stderr"))"
  [ "$(wc -l <"$W/stderr")" -eq 1 ] || fail "$name: stderr is not one line: $(cat "$W/stderr")"
  for f in "${frags[@]}"; do grep -qF -- "$f" "$W/stderr" || fail "$name: stderr lacks '$f': $(cat "$W/stderr")"; done
  [ -z "$(ls -A "$out" 2>/dev/null)" ] || fail "$name: wrote $(ls -A "$out")"
}
expect_bad no_layers "plain/counting.0001.exr" "layer colorA" -- "$W/plain"
mkdir -p "$W/mixed" && cp "$W/feat/"*.exr "$W/mixed/"
"$bin" render "$scene" -o "$W/other" --frames 2 --resolution 32x18 --spp 2 --reproducible --format exr --no-denoise \
  --denoise-features >/dev/null 2>&1
cp "$W/other/counting.0002.exr" "$W/mixed/"
expect_bad mixed_sizes "mixed/counting.0002.exr" "size" "32x18" -- "$W/mixed"
mkdir -p "$W/gap" && cp "$W/feat/"*.exr "$W/gap/" && rm "$W/gap/counting.0002.exr"
expect_bad frame_missing "gap/counting.0002.exr" "frame 2 is missing" -- "$W/gap" --temporal 1
expect_bad empty_folder "no EXR frames" -- "$W/plain/.labels"
expect_bad not_a_folder "not a folder" -- "$W/nope"

# A good folder: every frame as EXR + PNG, the same bytes for 1 and 2 threads.
"$bin" denoise "$W/feat" -o "$W/d1" --threads 1 --reproducible >/dev/null 2>&1 || fail "denoise --threads 1"
"$bin" denoise "$W/feat" -o "$W/d2" --threads 2 --reproducible >/dev/null 2>&1 || fail "denoise --threads 2"
for f in 1 2 3; do
  for ext in exr png; do
    n=counting.000$f.$ext
    [ -s "$W/d1/$n" ] || fail "denoise wrote no $n"
    cmp -s "$W/d1/$n" "$W/d2/$n" || fail "$n differs between 1 and 2 threads"
  done
done
oiiotool --info -v "$W/d1/counting.0002.exr" | grep -q "noisy.R" || fail "denoised EXR has no noisy layer"
# Resume: a removed frame is rewritten to the same bytes, the others are kept.
cp -a "$W/d1" "$W/d1.before"
rm "$W/d1/counting.0002.exr" "$W/d1/counting.0002.png"
touch -d '2001-01-01' "$W/d1/counting.0001.exr"
"$bin" denoise "$W/feat" -o "$W/d1" --skip-existing --reproducible >/dev/null 2>&1 || fail "denoise --skip-existing"
for n in counting.0002.exr counting.0002.png counting.0003.exr; do
  cmp -s "$W/d1/$n" "$W/d1.before/$n" || fail "resumed $n differs"
done
[ "$(stat -c %Y "$W/d1/counting.0001.exr")" -lt 1000000000 ] || fail "--skip-existing rewrote frame 1"
ls -A "$W/d1" | grep -q tmp && fail "temporaries left in the output folder"
# Temporal mode runs over the same folder (and is deterministic too).
"$bin" denoise "$W/feat" -o "$W/t1" --temporal 1 --reproducible >/dev/null 2>&1 || fail "denoise --temporal 1"
"$bin" denoise "$W/feat" -o "$W/t2" --temporal 1 --threads 1 --reproducible >/dev/null 2>&1 || fail "denoise --temporal 1 (1 thread)"
cmp -s "$W/t1/counting.0002.exr" "$W/t2/counting.0002.exr" || fail "temporal result depends on the thread count"
cmp -s "$W/t1/counting.0002.exr" "$W/d1/counting.0002.exr" && fail "--temporal 1 gave the single-frame result"
# The temporal blend (on by default with --temporal): a frame range, and a resumed folder, give the bytes of
# the whole run although each frame's blend reads its neighbours' denoised colour; --blend 0 turns it off.
"$bin" denoise "$W/feat" -o "$W/t3" --temporal 1 --frames 2-2 --reproducible >/dev/null 2>&1 || fail "denoise --frames 2-2"
cmp -s "$W/t1/counting.0002.exr" "$W/t3/counting.0002.exr" || fail "temporal frame 2 alone differs from the whole run's"
[ -e "$W/t3/counting.0001.exr" ] && fail "--frames 2-2 wrote frame 1"
rm "$W/t1/counting.0001.exr" "$W/t1/counting.0001.png"
"$bin" denoise "$W/feat" -o "$W/t1" --temporal 1 --skip-existing --reproducible >/dev/null 2>&1 || fail "temporal resume"
cmp -s "$W/t1/counting.0001.exr" "$W/t2/counting.0001.exr" || fail "resumed temporal frame 1 differs"
"$bin" denoise "$W/feat" -o "$W/t4" --temporal 1 --blend 0 --reproducible >/dev/null 2>&1 || fail "denoise --blend 0"
cmp -s "$W/t1/counting.0002.exr" "$W/t4/counting.0002.exr" && fail "--blend 0 gave the blended result"
"$bin" denoise "$W/feat" -o "$W/t5" --temporal 1 --blend 9 >/dev/null 2>&1 && fail "--blend 9 accepted"

# The farm script's second array: depends on the render array, denoises the same chunks.
dry=$("$src/tools/slurm-render.sh" "$scene" -o "$W/farm" --frames 1-20 --chunk 10 --denoise --temporal 1 --dry-run \
      --gesturetrace "$bin" 2>&1) || fail "slurm-render.sh --denoise --dry-run"
grep -q -- "--dependency=afterok:RENDER_JOB_ID" <<<"$dry" || fail "slurm --denoise: no afterok dependency"
grep -q -- "denoise $W/farm -o $W/farm/denoised --frames \$first-\$last --temporal 1" <<<"$dry" ||
  fail "slurm --denoise: no denoise task"
grep -q -- "--format exr --denoise-features" <<<"$dry" || fail "slurm --denoise: render task lacks the feature layers"

[ $failures -eq 0 ] && echo "denoise_folder: all checks passed"
exit $((failures > 0))
