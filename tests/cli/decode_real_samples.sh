#!/usr/bin/env bash
# gesturetrace decode --static on the six real MediaPipe samples (docs/reference/hand-kinematics.md section 9): every row
# decodes to its label, pass-through columns kept, output written atomically with -o.
# Args: $1 gesturetrace binary, $2 source dir, $3 build dir.
set -euo pipefail
bin=$1 src=$2 build=$3
data="$src/../shared/data/mediapipe-hands"
if [[ ! -f "$data/world_landmarks.csv" ]]; then echo "SKIP: $data absent"; exit 0; fi
out=$(mktemp -d "$build/decode_real.XXXXXX")
trap 'rm -rf "$out"' EXIT
for f in world_landmarks image_landmarks; do
  args=()
  [[ $f == image_landmarks ]] && args=(--aspect 1/1)
  "$bin" decode "$data/$f.csv" --static --library "$src/models/decoding.json" "${args[@]}" -o "$out/$f.csv"
  head -1 "$out/$f.csv" | grep -q '^label,sample_id,label,fingers_matched,' || { echo "bad header in $f"; exit 1; }
  [[ $(wc -l < "$out/$f.csv") -eq 7 ]] || { echo "expected 6 rows in $f"; exit 1; }
  # column 1 = expected label (peace == two), column 3 = decoded label
  awk -F, 'NR > 1 { want = ($1 == "peace") ? "two" : $1; if ($3 != want) { print "row " NR ": " $2 " decoded " $3 " want " want; bad = 1 } }
           END { exit bad }' "$out/$f.csv"
done
ls "$out" | grep -q tmp && { echo "temporary file left behind"; exit 1; }
echo OK
