#!/usr/bin/env bash
# Interruption and resume (issue 6): a short render is killed many times with a random signal (INT,
# TERM or KILL) after a random delay. After every kill each final-named frame must be byte-identical
# to an uninterrupted reference render (--reproducible), the labels sidecar must hold a subset of the
# reference's rows, and after INT/TERM the exit code is 130, the process stopped within a second of the
# signal (plus the process start-up time measured here, the allowance for a loaded machine: at a load
# of 9 on 2 cores start-up alone took 3.9 s) and no temporary file is left. Finally
# --skip-existing completes the range: frames and the labels sidecar cmp-equal the reference and
# idiff finds identical pixels. A last case interrupts a slow frame mid-render (per-tile cancel).
#   tests/cli/interrupt_resume.sh GESTURETRACE SOURCE_DIR BUILD_DIR [RUNS]
set -uo pipefail
bin=$1 src=$2
runs=${4:-20}
work=$(mktemp -d /tmp/gt-interrupt.XXXXXX)
trap 'rm -rf "$work"' EXIT
M=$src/models
fail() { echo "FAIL: $*"; exit 1; }
now() { date +%s.%N; }
# Arithmetic on fractional seconds with awk (POSIX, in every Debian base system; bc is not).
calc() { awk "BEGIN { print $1 }"; }
holds() { awk "BEGIN { exit !($1) }"; }

cat >"$work/scene.json" <<EOT
{"hand": "$M/hand-bones.glb", "gestures": "$M/gestures.json", "decoding": "$M/decoding.json",
 "sequence": {"gestures": ["fist", "one", "two", "three"], "minor_frames": 3, "hold_frames": 1},
 "camera": {"position": [0, 0.12, 0.45], "look_at": [0, 0.09, 0], "fov_deg": 35},
 "render": {"resolution": [48, 32], "spp": 2, "max_depth": 3, "seed": 1, "shutter": 0.5}}
EOT
args=(--resolution 48x32 --spp 2 --reproducible --threads 2)

t0=$(now)
"$bin" --version >/dev/null
t_boot=$(calc "$(now) - $t0")  # process start-up alone (dynamic loading): long on a loaded machine
stop_limit=$(calc "1.0 + $t_boot")  # "within a second" on an idle machine, scaled by how slow this one is
t0=$(now)
"$bin" render "$work/scene.json" -o "$work/ref" "${args[@]}" 2>"$work/ref.log" || fail "reference render: $(tail -1 "$work/ref.log")"
t_ref=$(calc "$(now) - $t0")
frames=$(ls "$work/ref" | grep -c '^frame\.[0-9]*\.exr$')
[ "$frames" -ge 10 ] || fail "reference has $frames frames"
[ -s "$work/ref/labels.csv" ] && [ -s "$work/ref/labels.json" ] || fail "reference lacks the labels sidecar"
# Keep the whole test near 90 s even on a slow (sanitizer) build: at most ~60 s of interrupted runs.
fit=$(calc "int(60 / ($t_ref + 0.5))")
[ "$fit" -lt "$runs" ] && runs=$(( fit > 5 ? fit : 5 ))
echo "reference: $frames frames in ${t_ref} s (start-up ${t_boot} s, stop limit ${stop_limit} s); $runs interrupted runs"

check_finals() {  # every final-named file in out is complete and agrees with the reference
  local f extra
  for f in "$work/out"/frame.*.exr; do
    [ -e "$f" ] || continue
    cmp -s "$f" "$work/ref/$(basename "$f")" || fail "run $1 ($2): $(basename "$f") differs from the reference (incomplete final file?)"
  done
  # labels.csv/json are merged from the frames finished so far (every 5 s and when the run ends, also
  # after INT/TERM), so an interrupted run's files list a subset of the frames: same header, every row
  # exactly as in the reference, and a complete JSON array.
  f="$work/out/labels.csv"
  if [ -e "$f" ]; then
    [ "$(head -1 "$f")" = "$(head -1 "$work/ref/labels.csv")" ] || fail "run $1 ($2): labels.csv header differs"
    extra=$(grep -Fxv -f "$work/ref/labels.csv" "$f")
    [ -z "$extra" ] || fail "run $1 ($2): labels.csv has rows the reference lacks: $extra"
  fi
  f="$work/out/labels.json"
  if [ -e "$f" ]; then
    [ "$(tail -1 "$f")" = "]" ] || fail "run $1 ($2): labels.json is not a complete array"
    extra=$(sed 's/,$//' "$f" | grep -Fxv -f <(sed 's/,$//' "$work/ref/labels.json"))
    [ -z "$extra" ] || fail "run $1 ($2): labels.json has lines the reference lacks: $extra"
  fi
}
temps() { find "$work/out" -name '.*.tmp.*' 2>/dev/null; }

signals=(INT TERM KILL)
max_stop=0 n_int=0 n_kill=0 n_done=0 n_early=0
RANDOM=${GT_TEST_SEED:-6}
for i in $(seq 1 "$runs"); do
  sig=${signals[$((RANDOM % 3))]}
  # A delay over the whole run, from while the scene loads to after the last frame. Not shorter than
  # 0.3 s: before main() installs its handlers (dynamic loading) a signal has its default effect.
  delay=$(calc "sprintf(\"%.3f\", 0.3 + $t_boot / 2 + ($t_ref - $t_boot / 2) * ($RANDOM % 1100) / 1000)")
  extra=()
  [ $((RANDOM % 2)) -eq 0 ] && extra=(--skip-existing)
  "$bin" render "$work/scene.json" -o "$work/out" "${args[@]}" "${extra[@]}" >/dev/null 2>"$work/run.log" &
  pid=$!
  sleep "$delay"
  ts=$(now)
  kill -s "$sig" "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
  rc=$?
  stop=$(calc "$(now) - $ts")
  case "$rc" in
    0) n_done=$((n_done + 1)) ;;  # finished before the signal arrived
    130) [ "$sig" != KILL ] || fail "run $i: exit 130 after KILL"
         n_int=$((n_int + 1))
         holds "$stop > $max_stop" && max_stop=$stop
         holds "$stop < $stop_limit" || fail "run $i: took ${stop} s to stop after SIG$sig (limit ${stop_limit} s)"
         [ -z "$(temps)" ] || fail "run $i: temporaries left after SIG$sig: $(temps)" ;;
    137) [ "$sig" = KILL ] || fail "run $i: killed by SIGKILL? rc 137 after SIG$sig"
         n_kill=$((n_kill + 1)) ;;
    143) # SIGTERM while the dynamic loader still runs (before main installs the handler; seconds on a
         # loaded machine): the default action, and nothing can have been written yet.
         [ "$sig" = TERM ] || fail "run $i: rc 143 after SIG$sig"
         [ -z "$(temps)" ] || fail "run $i: temporaries left after an early SIGTERM: $(temps)"
         n_early=$((n_early + 1)) ;;
    *) fail "run $i: SIG$sig after ${delay} s gave exit code $rc: $(tail -2 "$work/run.log")" ;;
  esac
  check_finals "$i" "SIG$sig after ${delay} s"
done
echo "runs: $runs ($n_int stopped by INT/TERM with exit 130, max ${max_stop} s to stop; $n_kill by KILL; $n_early TERM before main; $n_done finished first)"

"$bin" render "$work/scene.json" -o "$work/out" "${args[@]}" --skip-existing >/dev/null 2>"$work/resume.log" ||
  fail "resume: $(tail -1 "$work/resume.log")"
for f in $(cd "$work/ref" && ls frame.*.exr labels.csv labels.json); do
  cmp -s "$work/out/$f" "$work/ref/$f" || fail "after resume $f differs from the reference"
done
[ "$(ls "$work/out" | grep -c '^frame\.[0-9]*\.exr$')" -eq "$frames" ] || fail "resume left a different frame count"
[ -z "$(temps)" ] || fail "temporaries left after resume: $(temps)"
if command -v idiff >/dev/null 2>&1; then
  for f in "$work/ref"/frame.*.exr; do
    idiff -q -fail 0 -warn 0 "$f" "$work/out/$(basename "$f")" >/dev/null 2>&1 || fail "idiff: $(basename "$f") pixels differ"
  done
fi
echo "resume: $frames frames and labels.csv/json byte-identical to the uninterrupted render"

# A frame that takes several seconds: SIGINT in the middle of it must stop within a second (the
# renderer checks the flag per tile) and leave neither the frame nor a temporary.
"$bin" render "$work/scene.json" -o "$work/slow" --resolution 480x320 --spp 256 --frames 5 --threads 2 \
  >/dev/null 2>"$work/slow.log" &
pid=$!
# After start-up: a background job of a script inherits SIGINT ignored until main() installs the
# handler, so an earlier INT would be lost and the frame would run to the end.
sleep "$(calc "$t_boot * 1.5 + 1.5")"
ts=$(now)
kill -s INT "$pid"
wait "$pid"
rc=$?
stop=$(calc "$(now) - $ts")
[ "$rc" -eq 130 ] || fail "slow frame: exit $rc after SIGINT, expected 130: $(tail -1 "$work/slow.log")"
holds "$stop < $stop_limit" || fail "slow frame: ${stop} s to stop after SIGINT, limit ${stop_limit} s (per-tile cancel missing?)"
[ ! -e "$work/slow/frame.0005.exr" ] || fail "slow frame: an interrupted frame was written"
[ -z "$(find "$work/slow" -name '.*.tmp.*')" ] || fail "slow frame: temporaries left"
echo "slow frame: SIGINT mid-frame stopped in ${stop} s, exit 130, nothing written"
