#!/bin/bash
# cli.slurm_cluster: starts a private one-node Slurm cluster (munged, slurmctld, slurmd) inside its own
# network/mount/pid namespace and checks tools/slurm-render.sh (issue 7): chunked array renders are
# bit-identical to a single-machine render, a failing chunk makes --wait exit non-zero, and resubmitting
# renders only the missing frames; the dataset preset's annotations merge to the same bytes (issue 15). Args: $1 gesturetrace binary, $2 source dir, $3 build dir.
# Exit 77 (skip) if it cannot run here: not root, no namespaces, Slurm/munge not installable.
# GT_FARM_SCENE overrides the scene (default: scenes/benchmark.json, else the first scenes/*.json with
# at least 20 frames); frames 1-24 at most.
set -u
bin=$1 src=$2 build=$3
# --reproducible: no wall-clock metadata (render time, date) in the files, so they can compare byte for byte.
render_args=(--resolution 64x48 --spp 4 --reproducible)
chunk=6

log() { echo "slurm_cluster: $*"; }
fail() { echo "slurm_cluster: FAIL: $*" >&2; exit 1; }

if [ -z "${GT_FARM_INSIDE:-}" ]; then
  # ---- outside: prerequisites, temp dir, then re-run this script inside fresh namespaces ----
  [ "$(id -u)" = 0 ] || { log "SKIP: needs root (namespaces, daemons)"; exit 77; }
  command -v unshare >/dev/null && command -v ip >/dev/null || { log "SKIP: no unshare/ip"; exit 77; }
  unshare --net --uts --mount --pid --fork --mount-proc true 2>/dev/null \
    || { log "SKIP: cannot create namespaces here"; exit 77; }
  have_slurm() { for c in munged slurmctld slurmd sbatch scontrol sinfo; do command -v $c >/dev/null || return 1; done; }
  if ! have_slurm; then
    # A background apt job may hold the dpkg lock (maybe installing these very packages): wait for it.
    log "installing slurmctld slurmd slurm-client munge"
    apt_install() { DEBIAN_FRONTEND=noninteractive apt-get install -y -q -o DPkg::Lock::Timeout=900 \
                      slurmctld slurmd slurm-client munge >/dev/null; }
    apt_install || { apt-get update -q -o DPkg::Lock::Timeout=900 >/dev/null && apt_install; } \
      || { log "SKIP: cannot install slurm/munge packages"; exit 77; }
    have_slurm || { log "SKIP: slurm/munge commands missing after install"; exit 77; }
  fi
  tmp=$(mktemp -d /tmp/gt-slurm-test.XXXXXX) || fail "mktemp"
  # --pid + --kill-child: if this test is killed, unshare's child (PID 1 of the new pid namespace) is
  # killed, and with it the kernel ends every daemon and task inside; normally the inner script stops
  # them itself on every exit path.
  nspid=""
  trap '[ -n "$nspid" ] && kill -TERM "$nspid" 2>/dev/null && wait "$nspid"; rm -rf "$tmp"' EXIT
  trap 'exit 143' TERM INT HUP
  GT_FARM_INSIDE="$tmp" unshare --net --uts --mount --pid --fork --mount-proc --kill-child \
    bash "${BASH_SOURCE[0]}" "$@" &
  nspid=$!
  wait "$nspid"
  rc=$?
  nspid=""
  exit $rc
fi

# ---- inside the namespaces: PID 1 of a fresh pid namespace, empty network, private mounts ----
T=$GT_FARM_INSIDE
script="$src/tools/slurm-render.sh"
[ -x "$bin" ] || fail "gesturetrace binary '$bin' not executable"
[ -f "$script" ] || fail "missing $script"

# ---- the scene: at least 20 frames ----
frame_count() { local r; r=$("$bin" render "$1" --list-frames 2>/dev/null | tr -d '[:space:]') || return 1
                [[ $r =~ ^1-([0-9]+)$ ]] && echo "${BASH_REMATCH[1]}"; }
scene=${GT_FARM_SCENE:-}
if [ -z "$scene" ]; then
  for s in "$src"/scenes/benchmark.json "$src"/scenes/*.json; do
    n=$(frame_count "$s") && [ "$n" -ge 20 ] && { scene=$s; break; }
  done
  [ -n "$scene" ] || { log "SKIP: no scenes/*.json with at least 20 frames"; exit 77; }
fi
n=$(frame_count "$scene") || fail "'$bin render $scene --list-frames' did not print 1-N"
[ "$n" -ge 20 ] || fail "scene $scene has only $n frames, need 20"
[ "$n" -le 24 ] || n=24   # frames 1-24 of a longer sequence keep the test short
log "scene $scene, frames 1-$n, chunks of $chunk, render args ${render_args[*]}"

source "$src/tests/farm/one_node_cluster.sh" || fail "missing tests/farm/one_node_cluster.sh"
on_exit() {
  local rc=$?
  if [ $rc != 0 ] && [ $rc != 77 ]; then
    log "daemon logs (tail):"; tail -n 15 "$T"/log/*.log 2>/dev/null | sed 's/^/  /'
    for l in "$T"/out*/logs/*.log; do [ -f "$l" ] && { echo "  --- $l"; tail -n 5 "$l" | sed 's/^/  /'; }; done
  fi
  farm_cluster_stop
  exit $rc
}
trap on_exit EXIT
farm_cluster_start "$T" 2 || {
  rc=$?
  if [ "$rc" = 77 ]; then echo "slurm_cluster: SKIP: slurmd needs a cgroup file system and this machine has none"; exit 77; fi
  fail "cluster did not start"
}
log "cluster up: $(timeout 5 sinfo -h -o '%P %D nodes %c CPUs %t')"

# ---- reference: the whole sequence on one machine, outside Slurm ----
t0=$(date +%s.%N)
"$bin" render "$scene" -o "$T/ref" --frames "1-$n" --threads 2 "${render_args[@]}" > "$T/log/ref.out" 2>&1 \
  || fail "single-machine render failed: $(tail -n 3 "$T/log/ref.out")"
t1=$(date +%s.%N)
# Every file a render leaves (frames, label sidecars, their per-frame rows), minus farm logs and temps.
output_files() { (cd "$1" && find . -type f ! -path './logs/*' ! -name '.*.tmp.*' | sort); }
mapfile -t names < <(cd "$T/ref" && ls | grep -E '\.[0-9]{4,}\.(exr|png)$')
[ ${#names[@]} = "$n" ] || fail "reference render wrote ${#names[@]} frame files, expected $n: ${names[*]}"
mapfile -t ref_files < <(output_files "$T/ref")
log "reference render: $n frames in $(awk -v a=$t0 -v b=$t1 'BEGIN{printf "%.1f", b-a}') s"

same_as_ref() {  # $1 = folder: exactly the reference's files (frames, sidecars), each byte-identical
  local d=$1 f got
  got=$(output_files "$d")
  [ "$got" = "$(printf '%s\n' "${ref_files[@]}")" ] || {
    echo "$d holds other files than the reference: $(diff <(printf '%s\n' "${ref_files[@]}") <(echo "$got") | grep '^[<>]' | tr '\n' ' ')"
    return 1; }
  for f in "${ref_files[@]}"; do cmp -s "$T/ref/$f" "$d/$f" || { echo "$d/$f differs from the reference"; return 1; }; done
}

# dry-run prints the array over first frames with step = chunk and submits nothing
dry=$("$script" "$scene" -o "$T/dry" --frames "1-$n" --chunk $chunk --gesturetrace "$bin" --dry-run "${render_args[@]}") \
  || fail "--dry-run failed"
grep -q -- "--array=1-$n:$chunk" <<< "$dry" || fail "--dry-run lacks --array=1-$n:$chunk: $dry"
[ ! -e "$T/dry" ] || fail "--dry-run created its output folder"
# --allow-path (made absolute: tasks run in the output folder) and --limit reach every task (issue 18)
mkdir -p "$T/assets"
dry=$(cd "$T" && "$script" "$scene" -o "$T/dry" --frames "1-$n" --gesturetrace "$bin" --dry-run \
        --allow-path assets --limit frames=500 "${render_args[@]}") || fail "--dry-run with --allow-path failed"
grep -q -- "--allow-path $T/assets --limit frames=500" <<< "$dry" || fail "task script lacks the roots: $dry"

# ---- 1: chunked farm render == single-machine render ----
t0=$(date +%s.%N)
"$script" "$scene" -o "$T/out" --frames "1-$n" --chunk $chunk --cpus-per-task 1 --wait --gesturetrace "$bin" \
  "${render_args[@]}" > "$T/log/farm1.out" 2>&1 || fail "farm render failed: $(cat "$T/log/farm1.out")"
t1=$(date +%s.%N)
msg=$(same_as_ref "$T/out") || fail "farm render: $msg"
tasks=$(ls "$T/out/logs/"*.log | wc -l)
[ "$tasks" = $(( (n + chunk - 1) / chunk )) ] || fail "expected $(( (n + chunk - 1) / chunk )) task logs, found $tasks"
log "farm render: $n frames in $tasks tasks, $(awk -v a=$t0 -v b=$t1 'BEGIN{printf "%.1f", b-a}') s, bit-identical"

# ---- 2: a chunk that fails is reported and --wait exits non-zero ----
# Frame 8's final path is a directory, so the renderer's rename onto it fails (chunk 7-12).
bad=${names[7]}
mkdir -p "$T/out2/$bad"
"$script" "$scene" -o "$T/out2" --frames "1-$n" --chunk $chunk --cpus-per-task 1 --wait --gesturetrace "$bin" \
  "${render_args[@]}" > "$T/log/farm2.out" 2>&1
rc=$?
[ $rc = 1 ] || fail "--wait with a failing frame exited $rc, expected 1: $(cat "$T/log/farm2.out")"
grep -q "chunk 7-12 failed" "$T/log/farm2.out" || fail "failed chunk 7-12 not reported: $(cat "$T/log/farm2.out")"
grep -q "frames missing: 8" "$T/log/farm2.out" || fail "missing frame 8 not reported: $(cat "$T/log/farm2.out")"
log "failing chunk reported, --wait exited 1"

# ---- 3: resubmitting the same command renders only what is missing ----
rmdir "$T/out2/$bad"
before=$(cd "$T/out2" && for f in "${names[@]}"; do [ -f "$f" ] && stat -c '%n %i %Y' "$f"; done)
"$script" "$scene" -o "$T/out2" --frames "1-$n" --chunk $chunk --cpus-per-task 1 --wait --gesturetrace "$bin" \
  "${render_args[@]}" > "$T/log/farm3.out" 2>&1 || fail "resubmit failed: $(cat "$T/log/farm3.out")"
msg=$(same_as_ref "$T/out2") || fail "after resubmit: $msg"
after=$(cd "$T/out2" && while read -r f _; do stat -c '%n %i %Y' "$f"; done <<< "$before")
[ "$before" = "$after" ] || fail "resubmit rewrote frames that already existed"
log "resubmit rendered only the missing frames; all $n identical to the reference"
"$script" "$scene" -o "$T/out2" --frames "1-$n" --gesturetrace "$bin" --check >/dev/null || fail "--check reports missing frames"

# ---- 4: the dataset preset with annotations (issue 15) as one job array: frames, labels and the merged
# annotation files (each task merges its rows at its end, under the folder lock) equal one machine's ----
ds=$src/scenes/dataset.json ds_args=(--resolution 32x32 --spp 1 --reproducible)
"$bin" render "$ds" -o "$T/ds-ref" --frames 1-12 --threads 2 "${ds_args[@]}" > "$T/log/ds-ref.out" 2>&1 \
  || fail "dataset reference render failed: $(tail -n 3 "$T/log/ds-ref.out")"
# 10,000 frames in chunks of 10 are one array of chunk indices 0-999 (frame numbers pass MaxArraySize).
dry=$("$script" "$ds" -o "$T/ds-dry" --chunk 10 --gesturetrace "$bin" --dry-run) || fail "dataset --dry-run failed"
grep -q -- "--array=0-999 " <<< "$dry" || fail "10,000 frames are not one array 0-999: $(head -1 <<< "$dry")"
grep -q 'first=$(( 1 + SLURM_ARRAY_TASK_ID \* 10 ))' <<< "$dry" || fail "chunk-index task script: $dry"
# The same chunk-index ids at small size, on the cluster (3 tasks of 4 frames).
"$script" "$ds" -o "$T/ds" --frames 1-12 --chunk 4 --array-ids chunk-index --cpus-per-task 1 --wait --gesturetrace "$bin" "${ds_args[@]}" \
  > "$T/log/ds.out" 2>&1 || fail "dataset farm render failed: $(cat "$T/log/ds.out")"
for f in annotations.coco.json keypoints.csv parts.json labels.csv $(cd "$T/ds-ref" && ls hand.*.png); do
  cmp -s "$T/ds-ref/$f" "$T/ds/$f" || fail "dataset farm render: $f differs from the single-machine render"
done
[ "$(ls "$T/ds/.annotations" | grep -c '\.json$')" = 12 ] || fail "dataset farm render: not 12 annotation rows"
[ "$(ls "$T/ds/logs/"*_[0-2].log | wc -l)" = 3 ] || fail "dataset farm render: expected task logs _0 _1 _2: $(ls "$T/ds/logs")"
log "dataset preset: 12 frames in 3 array tasks (ids 0-2), frames and merged annotations byte-identical"
log "PASS"
exit 0
