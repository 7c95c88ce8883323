#!/bin/bash
# measure_scaling.sh: frames/hour of tools/slurm-render.sh on the private one-node cluster with 1 and
# with 2 array tasks of 1 CPU each, next to a plain 1-thread render and a 1-frame run (the per-process
# start-up: scene, glTF, Embree BLAS). Numbers for docs/farm.md. Needs root and slurm/munge.
# usage: tests/farm/measure_scaling.sh GESTURETRACE SCENE [render args, e.g. --resolution 160x120 --spp 8]
set -u
if [ -z "${GT_FARM_INSIDE:-}" ]; then
  [ $# -ge 2 ] || { sed -n 5p "$0" >&2; exit 2; }
  tmp=$(mktemp -d /tmp/gt-slurm-measure.XXXXXX) || exit 2
  nspid=""
  trap '[ -n "$nspid" ] && kill -TERM "$nspid" 2>/dev/null && wait "$nspid"; rm -rf "$tmp"' EXIT
  trap 'exit 143' TERM INT HUP
  GT_FARM_INSIDE="$tmp" unshare --net --uts --mount --pid --fork --mount-proc --kill-child \
    bash "${BASH_SOURCE[0]}" "$@" &
  nspid=$!
  wait "$nspid"; rc=$?; nspid=""
  exit $rc
fi

T=$GT_FARM_INSIDE
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
bin=$(realpath "$1") scene=$(realpath "$2"); shift 2
args=("$@")
source "$here/one_node_cluster.sh"
trap 'farm_cluster_stop' EXIT
farm_cluster_start "$T" 2 || exit 1
script="$here/../../tools/slurm-render.sh"
range=$("$bin" render "$scene" --list-frames | tr -d '[:space:]') || exit 1
n=${range#1-}
now() { date +%s.%N; }
secs() { awk -v a="$1" -v b="$2" 'BEGIN{printf "%.2f", b-a}'; }
per_hour() { awk -v n="$1" -v s="$2" 'BEGIN{printf "%.0f", n*3600/s}'; }

t0=$(now); "$bin" render "$scene" -o "$T/one" --frames 1-1 --threads 1 "${args[@]}" >/dev/null 2>&1 || exit 1; t1=$(now)
one=$(secs "$t0" "$t1")
t0=$(now); "$bin" render "$scene" -o "$T/plain" --frames "1-$n" --threads 1 "${args[@]}" >/dev/null 2>&1 || exit 1; t1=$(now)
plain=$(secs "$t0" "$t1")
echo "scene $scene, $n frames, render args: ${args[*]:-(scene defaults)}"
echo "plain process, 1 thread, 1 frame:      $one s (start-up + 1 frame)"
echo "plain process, 1 thread, $n frames:    $plain s = $(per_hour "$n" "$plain") frames/hour"

for tasks in 1 2; do
  chunk=$(( (n + tasks - 1) / tasks ))
  out="$T/farm$tasks"
  t0=$(now)
  job=$("$script" "$scene" -o "$out" --chunk "$chunk" --cpus-per-task 1 --gesturetrace "$bin" "${args[@]}" 2>/dev/null) || exit 1
  # Poll the tasks' status files (sbatch --wait polls every 2-32 s, too coarse to time with).
  until [ "$(ls "$out/logs/status/${job}_"*.rc 2>/dev/null | wc -l)" = "$tasks" ]; do sleep 0.1; done
  t1=$(now)
  wall=$(secs "$t0" "$t1")
  task_secs=$(cat "$out/logs/status/${job}_"*.rc | awk '{printf "%s%s s (frames %s)", (NR>1?", ":""), $4, $2}')
  bad=$(awk '$1 != 0' "$out/logs/status/${job}_"*.rc)
  [ -z "$bad" ] || { echo "a task failed: $bad"; exit 1; }
  same=identical; for f in "$T/plain"/*; do cmp -s "$f" "$out/$(basename "$f")" || same=DIFFERENT; done
  echo "slurm, $tasks task(s) x 1 CPU, chunk $chunk: $wall s submit-to-done = $(per_hour "$n" "$wall") frames/hour; tasks: $task_secs; frames $same to plain"
done
