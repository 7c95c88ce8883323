#!/usr/bin/env bash
# gesturetrace decode on the long per-joint CSV `gesturetrace motion` writes (frame,from_gesture,to_gesture,
# joint,x,y,z): a generated sequence one -> two -> one (held) decodes to snapshots "one" (cause start: the
# hand shown from the first frame), "two" then "one", each with its frame passed through, and a margin. The hand is built here from fixed 2-D finger rays (no motion module).
# Args: $1 gesturetrace binary, $2 source dir, $3 build dir.
set -euo pipefail
bin=$1 src=$2 build=$3
dir=$(mktemp -d "$build/decode_motion.XXXXXX")
trap 'rm -rf "$dir"' EXIT
awk 'BEGIN {
  pi = 3.14159265358979; OFS = ",";
  print "frame,from_gesture,to_gesture,joint,x,y,z,extra";
  split("thumb index middle ring pinky", fname, " ");
  # knuckle (x, y, z) mm, palmar +z; bone lengths
  bx[1]=26.7; by[1]=23.4; bz[1]=15.2; bx[2]=23.8; by[2]=87.4; bz[2]=3.8; bx[3]=0; by[3]=94.7; bz[3]=0;
  bx[4]=-23.8; by[4]=82.7; bz[4]=2.7; bx[5]=-40.7; by[5]=70.4; bz[5]=8.8;
  nframes = 0;
  for (seg = 0; seg < 3; seg++) for (j = (seg == 0 ? 0 : 1); j <= 10; j++) {
    t = j / 10.0;
    mid = (seg == 0) ? t : (seg == 1 ? 1 - t : 0);      # middle finger open fraction
    if (seg == 2) { mid = 0; }
    for (f = 1; f <= 5; f++) {
      curl = (f == 2) ? 0 : (f == 3 ? (1 - mid) : 1);
      if (f == 1) curl = 0.6;
      # straight-line metacarpal direction, flexing each joint by curl * (85, 100, 67) deg toward +z
      dx = bx[f]; dy = by[f]; n = sqrt(dx*dx + dy*dy); dx /= n; dy /= n;
      if (f == 1) { dx = 0.7; dy = 0.7 }
      ang = 0; px = bx[f]; py = by[f]; pz = bz[f];
      base = (f == 1) ? "thumb-metacarpal" : fname[f] "-finger-phalanx-proximal";
      names[1] = (f == 1) ? "thumb-phalanx-proximal" : fname[f] "-finger-phalanx-intermediate";
      names[2] = (f == 1) ? "thumb-phalanx-distal" : fname[f] "-finger-phalanx-distal";
      names[3] = (f == 1) ? "thumb-tip" : fname[f] "-finger-tip";
      if (f > 1) print nframes, "one", "two", fname[f] "-finger-metacarpal", bx[f] * 0.2, by[f] * 0.2, 0, "x";
      print nframes, "one", "two", base, px, py, pz, "x";
      split("85 100 67", fl, " "); split("45 27 19", len, " ");
      for (k = 1; k <= 3; k++) {
        ang += curl * fl[k] * pi / 180;
        px += len[k] * cos(ang) * dx; py += len[k] * cos(ang) * dy; pz += len[k] * sin(ang);
        print nframes, "one", "two", names[k], px, py, pz, "x";
      }
    }
    print nframes, "one", "two", "wrist", 0, 0, 0, "x";
    nframes++;
  }
}' > "$dir/motion.csv"
"$bin" decode "$dir/motion.csv" --library "$src/models/decoding.json" -o "$dir/out.csv"
head -1 "$dir/out.csv" | grep -q '^frame,from_gesture,to_gesture,record,label,fingers_matched,cause' || { cat "$dir/out.csv"; exit 1; }
labels=$(awk -F, 'NR > 1 { printf "%s ", $5 }' "$dir/out.csv")
[[ $labels == "one two one " ]] || { echo "labels: '$labels'"; cat "$dir/out.csv"; exit 1; }
frames=$(awk -F, 'NR > 1 { printf "%s ", $1 }' "$dir/out.csv")
[[ $frames == "0 11 21 " ]] || { echo "frames: '$frames'"; cat "$dir/out.csv"; exit 1; }
causes=$(awk -F, 'NR > 1 { printf "%s ", $7 }' "$dir/out.csv")
[[ $causes == "start "* ]] || { echo "causes: '$causes'"; cat "$dir/out.csv"; exit 1; }
head -1 "$dir/out.csv" | grep -q ',margin,runner_up$' || { echo "no margin columns"; exit 1; }
# Every answer here fits (margin > 0); --min-margin above any margin (they are at most 1) makes them unknown.
awk -F, 'NR > 1 && !($13 > 0) { print "margin " $13 " in row " NR; bad = 1 } END { exit bad }' "$dir/out.csv"
"$bin" decode "$dir/motion.csv" --library "$src/models/decoding.json" --min-margin 1.5 -o "$dir/weak.csv"
labels=$(awk -F, 'NR > 1 { printf "%s ", $5 }' "$dir/weak.csv")
[[ $labels == "unknown unknown unknown " ]] || { echo "--min-margin labels: '$labels'"; exit 1; }
echo OK
