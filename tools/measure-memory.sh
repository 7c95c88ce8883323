#!/usr/bin/env bash
# Memory under load (issue 6): peak RSS (/usr/bin/time -v) of
#   render: a random gesture sequence at 32x24, 1 spp, EXR, for 100 and 2000 frames (no growth expected);
#   decode: 10k and 1M wide landmark rows streamed through a pipe (constant memory expected).
# Prints one line per run and a verdict; exit 1 if the long run's peak exceeds the short one's by more
# than 10% + 16 MB. Long: a few minutes; not a ctest test.
#   tools/measure-memory.sh [GESTURETRACE] [SHORT_FRAMES LONG_FRAMES]   default build/gesturetrace 100 2000
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build/gesturetrace}
short=${2:-100} long=${3:-2000}
[ -x "$bin" ] || { echo "measure-memory: no $bin; build first" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "measure-memory: needs /usr/bin/time (apt-get install time)" >&2; exit 2; }
work=$(mktemp -d /tmp/gt-memory.XXXXXX)
trap 'rm -rf "$work"' EXIT
M=$PWD/models

peak_kb() { grep 'Maximum resident set size' "$1" | grep -o '[0-9]*$'; }
wall() { grep 'Elapsed (wall clock)' "$1" | sed 's/.*): //'; }

frames_needed=$(( long + 10 ))
count=$(( frames_needed / 9 + 2 ))  # 8 minor + 1 hold frames per gesture
cat >"$work/scene.json" <<EOT
{"hand": "$M/hand-bones.glb", "gestures": "$M/gestures.json", "decoding": "$M/decoding.json",
 "sequence": {"random": {"count": $count, "seed": 11}, "minor_frames": 8, "hold_frames": 1},
 "camera": {"position": [0, 0.12, 0.45], "look_at": [0, 0.09, 0], "fov_deg": 35},
 "render": {"resolution": [32, 24], "spp": 1, "max_depth": 3, "seed": 1, "shutter": 0.5}}
EOT

declare -A rss
for n in "$short" "$long"; do
  /usr/bin/time -v "$bin" render "$work/scene.json" -o "$work/frames-$n" --frames "1-$n" --resolution 32x24 --spp 1 \
    --reproducible >/dev/null 2>"$work/render-$n.log" || { tail -3 "$work/render-$n.log"; exit 1; }
  rss[render$n]=$(peak_kb "$work/render-$n.log")
  echo "render $n frames 32x24 1 spp: peak RSS $((rss[render$n] / 1024)) MB, wall $(wall "$work/render-$n.log")," \
       "$(ls "$work/frames-$n" | grep -c '\.exr$') frames written"
  rm -rf "$work/frames-$n"
done

# Landmark rows: the six MediaPipe hands of the shared sample, repeated (x, y, z in image units).
sample=/work/shared/data/mediapipe-hands/image_landmarks.csv
[ -f "$sample" ] || sample=tests/fuzz/corpus/landmark_csv/image_landmarks.csv
tail -n +2 "$sample" | cut -d, -f3- >"$work/rows"
for n in 10000 1000000; do
  # (yes ends by SIGPIPE when head has enough: not a failure under pipefail)
  { head -1 "$sample" | cut -d, -f3-; { yes "$(cat "$work/rows")" || true; } | head -n "$n"; } |
    /usr/bin/time -v "$bin" decode /dev/stdin --library models/decoding.json -o /dev/null 2>"$work/decode-$n.log" ||
    { tail -3 "$work/decode-$n.log"; exit 1; }
  rss[decode$n]=$(peak_kb "$work/decode-$n.log")
  echo "decode $n rows: peak RSS $((rss[decode$n] / 1024)) MB, wall $(wall "$work/decode-$n.log")"
done

verdict=0
check() {  # name small large
  if [ "$3" -gt $(( $2 + $2 / 10 + 16384 )) ]; then echo "GROWTH: $1: $2 kB -> $3 kB"; verdict=1; fi
}
check render "${rss[render$short]}" "${rss[render$long]}"
check decode "${rss[decode10000]}" "${rss[decode1000000]}"
[ "$verdict" -eq 0 ] && echo "measure-memory: no growth (render ${short}->${long} frames, decode 10k->1M rows)"
exit $verdict
