#!/bin/bash
# slurm-render.sh: render a gesturetrace sequence on a Slurm farm as one job array, one task per chunk
# of frames (issue 7). Each task runs `gesturetrace render SCENE -o DIR --frames A-B --skip-existing`
# with --threads from SLURM_CPUS_PER_TASK; because every sample is hashed from (seed, frame, pixel,
# sample), the frames are bit-identical to a single-machine render. Resubmitting the same command
# renders only the frames that are missing. docs/farm.md explains cluster use and scaling.
set -u

usage() {
  cat <<'EOF'
usage: slurm-render.sh SCENE -o DIR [options] [--] [extra render args...]
  -o DIR                output folder (on a filesystem every node shares); logs go to DIR/logs/
  --frames A-B          frames to render (default: `gesturetrace render SCENE --list-frames`)
  --chunk N             frames per array task (default 10); array task id = first frame of its chunk
                        (minus the first frame if the range reaches MaxArraySize), or the chunk's index
                        0..chunks-1 when frame numbers do not fit (10,000 frames in chunks of 10: 0-999)
  --array-ids MODE      auto (default), first-frame or chunk-index: how array task ids name chunks
  --cpus-per-task N     CPUs per task, passed to gesturetrace as --threads (default 1)
  --partition P         Slurm partition
  --time T              Slurm time limit per task (e.g. 00:30:00)
  --wait                wait for the array (sbatch --wait); exit 1 if a chunk failed or a frame is missing
  --check               submit nothing: report missing frames of --frames in DIR (exit 1 if any)
  --dry-run             print the sbatch command and the task script, submit nothing
  --denoise             render EXR with the denoiser's layers (--format exr --denoise-features --no-denoise), then
                        submit a second job array, depending on the render array (afterok), that runs
                        `gesturetrace denoise DIR -o DIR/denoised --frames A-B --skip-existing` per chunk
  --temporal N          with --denoise: filter over N frames before and after (default 0; 2 meets the
                        flicker target), then blend each frame with its neighbours (denoise --blend 1);
                        each chunk recomputes what it needs beyond its ends, so it gives the same bytes
  --gesturetrace BIN    the gesturetrace binary, same path on every node
                        (default: $GESTURETRACE, else build/gesturetrace next to tools/, else PATH)
  --allow-path DIR      another folder the scene's files may come from (repeatable; made absolute and
                        passed to every task and to --list-frames; docs/farm-safety.md)
  --limit NAME=N        a resource limit for every task and --list-frames (repeatable; docs/farm-safety.md)
Any other arguments (e.g. --spp 4 --resolution 64x48) are passed to every `gesturetrace render`.
Exit: 0 ok, 1 a chunk failed or frames are missing, 2 usage error or submission failed.
EOF
}

die() { echo "slurm-render: $*" >&2; exit 2; }
abspath() { case $1 in /*) printf '%s' "$1";; *) printf '%s/%s' "$PWD" "$1";; esac; }

[ $# -ge 1 ] || { usage >&2; exit 2; }
case $1 in -h|--help) usage; exit 0;; -*) die "the first argument must be the scene file (see --help)";; esac
scene=$(abspath "$1"); shift
out="" frames="" chunk=10 cpus=1 partition="" time_limit="" wait=0 dry=0 check=0 bin="${GESTURETRACE:-}"
denoise=0 temporal=0 ids=auto
extra=() roots=()
need() { [ $# -ge 2 ] && [ -n "$2" ] || die "$1 needs a value"; }
while [ $# -gt 0 ]; do
  case $1 in
    -o|--output) need "$@"; out=$2; shift 2;;
    --frames) need "$@"; frames=$2; shift 2;;
    --chunk) need "$@"; chunk=$2; shift 2;;
    --array-ids) need "$@"; ids=$2; shift 2;;
    --cpus-per-task) need "$@"; cpus=$2; shift 2;;
    --partition) need "$@"; partition=$2; shift 2;;
    --time) need "$@"; time_limit=$2; shift 2;;
    --gesturetrace) need "$@"; bin=$2; shift 2;;
    --allow-path) need "$@"; [ -d "$2" ] || die "--allow-path '$2' is not a folder"
      roots+=(--allow-path "$(cd "$2" && pwd -P)"); shift 2;;
    --allow-path=*) die "write --allow-path DIR (two arguments)";;
    --limit) need "$@"; roots+=(--limit "$2"); shift 2;;
    --wait) wait=1; shift;;
    --denoise) denoise=1; shift;;
    --temporal) need "$@"; temporal=$2; shift 2;;
    --check) check=1; shift;;
    --dry-run) dry=1; shift;;
    -h|--help) usage; exit 0;;
    --) shift; extra+=("$@"); break;;
    --threads|--skip-existing|--list-frames|--frames=*|--threads=*)
      die "$1 is set by slurm-render.sh itself";;
    *) extra+=("$1"); shift;;
  esac
done
[ -f "$scene" ] || die "scene '$scene' does not exist"
[ -n "$out" ] || die "-o DIR is required"
out=$(abspath "$out")
[[ $chunk =~ ^[1-9][0-9]*$ ]] || die "--chunk must be a positive integer, got '$chunk'"
[[ $cpus =~ ^[1-9][0-9]*$ ]] || die "--cpus-per-task must be a positive integer, got '$cpus'"
[[ $temporal =~ ^[0-8]$ ]] || die "--temporal must be 0..8, got '$temporal'"
case $ids in auto|first-frame|chunk-index) ;; *) die "--array-ids must be auto, first-frame or chunk-index, got '$ids'";; esac
[ $denoise = 1 ] && extra+=(--format exr --denoise-features --no-denoise)

if [ -z "$bin" ]; then
  here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
  if [ -x "$here/../build/gesturetrace" ]; then bin="$here/../build/gesturetrace"
  else bin=$(command -v gesturetrace) || die "no gesturetrace binary: pass --gesturetrace BIN"; fi
fi
[ -x "$bin" ] || die "gesturetrace binary '$bin' is not executable"
bin=$(abspath "$bin")

if [ -z "$frames" ]; then
  frames=$("$bin" render "$scene" --list-frames ${roots[@]+"${roots[@]}"}) || die "'$bin render $scene --list-frames' failed"
  frames=$(printf '%s' "$frames" | tr -d '[:space:]')
fi
[[ $frames =~ ^([0-9]+)-([0-9]+)$ ]] || die "--frames must be A-B, got '$frames'"
first=$((10#${BASH_REMATCH[1]})) last=$((10#${BASH_REMATCH[2]}))
[ "$first" -ge 1 ] && [ "$first" -le "$last" ] || die "bad frame range $frames"

# Frames present in DIR: a non-empty regular file <name>.<frame, at least 4 digits>.exr|png. Temp files
# the renderer writes before its rename never end in that pattern, and a directory never counts.
missing_frames() {
  declare -A have=()
  local f n
  while IFS= read -r f; do
    n=${f%.*}; n=${n##*.}
    have[$((10#$n))]=1
  done < <(find "$out" -maxdepth 1 -type f -size +0 \( -name '*.[0-9][0-9][0-9][0-9]*.exr' \
             -o -name '*.[0-9][0-9][0-9][0-9]*.png' \) -printf '%f\n' 2>/dev/null | grep -E '\.[0-9]{4,}\.(exr|png)$')
  for ((f = first; f <= last; f++)); do [ -n "${have[$f]:-}" ] || printf '%d\n' "$f"; done
}

# Collapses a sorted list of frame numbers into "3-5 9 12-14".
ranges() { awk 'NR==1{a=b=$1;next} $1==b+1{b=$1;next} {printf "%s ", (a==b?a:a"-"b); a=b=$1}
                END{if(NR) printf "%s", (a==b?a:a"-"b)}'; }

if [ $check = 1 ]; then
  miss=$(missing_frames)
  if [ -n "$miss" ]; then
    echo "slurm-render: $(printf '%s\n' "$miss" | wc -l) of $((last - first + 1)) frames missing in $out: $(printf '%s\n' "$miss" | ranges)"
    exit 1
  fi
  echo "slurm-render: all $((last - first + 1)) frames $first-$last present in $out"
  exit 0
fi

# Array task id = first frame of its chunk; Slurm only accepts ids below MaxArraySize (default 1001),
# so later frame ranges count ids from 0 and each task adds the offset back.
max_array=""
command -v scontrol >/dev/null && max_array=$(timeout 10 scontrol show config 2>/dev/null | awk '$1 == "MaxArraySize" {print $3}')
[[ $max_array =~ ^[0-9]+$ ]] || max_array=1001
offset=0
nchunks=$(( (last - first) / chunk + 1 ))
if [ $ids = auto ]; then
  ids=first-frame
  [ "$last" -lt "$max_array" ] || offset=$first
  [ $((last - offset)) -lt "$max_array" ] || ids=chunk-index
elif [ $ids = first-frame ]; then
  [ "$last" -lt "$max_array" ] || offset=$first
  [ $((last - offset)) -lt "$max_array" ] || die "frames $first-$last need array ids up to $((last - offset)) but MaxArraySize is $max_array: use --array-ids chunk-index, raise MaxArraySize in slurm.conf or submit several --frames ranges"
fi
# chunk-index: task id k renders frames first + k chunk ..; the array is 0..nchunks-1 with step 1.
if [ $ids = chunk-index ]; then
  [ $((nchunks - 1)) -lt "$max_array" ] || die "$nchunks chunks need array ids up to $((nchunks - 1)) but MaxArraySize is $max_array: use a larger --chunk, raise MaxArraySize in slurm.conf or submit several --frames ranges"
  array_spec="0-$((nchunks - 1))"
  task_first="\$(( $first + SLURM_ARRAY_TASK_ID * $chunk ))" task_step=$chunk
else
  array_spec="$((first - offset))-$((last - offset)):$chunk"
  task_first="\$((SLURM_ARRAY_TASK_ID + $offset))" task_step="\${SLURM_ARRAY_TASK_STEP:-$chunk}"
fi
# The array task id (and so the log name) of the chunk starting at frame $1.
task_id() { if [ $ids = chunk-index ]; then echo $(( ($1 - first) / chunk )); else echo $(( $1 - offset )); fi; }

# The task script: baked-in absolute paths (nodes share the filesystem), chunk bounds from the array.
q() { printf '%q' "$1"; }
extra_q=""
for a in ${roots[@]+"${roots[@]}"} ${extra[@]+"${extra[@]}"}; do extra_q+=" $(q "$a")"; done
task_script=$(cat <<EOF
#!/bin/bash
# gesturetrace farm task (generated by tools/slurm-render.sh): renders one chunk of $chunk frames ($ids ids).
set -u
first=$task_first
last=\$((first + $task_step - 1))
[ \$last -le $last ] || last=$last
threads=\${SLURM_CPUS_PER_TASK:-1}
echo "gesturetrace farm: job \${SLURM_ARRAY_JOB_ID} task \${SLURM_ARRAY_TASK_ID} frames \$first-\$last on \$(hostname), \$threads threads"
t0=\$(date +%s.%N)
$(q "$bin") render $(q "$scene") -o $(q "$out") --frames \$first-\$last --threads \$threads --skip-existing$extra_q
rc=\$?
t1=\$(date +%s.%N)
status=$(q "$out/logs/status")/\${SLURM_ARRAY_JOB_ID}_\$first.rc
echo "\$rc \$first-\$last \$(hostname) \$(awk -v a=\$t0 -v b=\$t1 'BEGIN{printf "%.3f", b-a}')" > "\$status.tmp.\$\$" && mv -f "\$status.tmp.\$\$" "\$status"
echo "gesturetrace farm: frames \$first-\$last exit \$rc"
exit \$rc
EOF
)

# The denoise task script (--denoise): the same chunks, over the rendered folder.
denoise_script=$(cat <<EOF
#!/bin/bash
# gesturetrace farm denoise task (generated by tools/slurm-render.sh): one chunk of $chunk frames ($ids ids).
set -u
first=$task_first
last=\$((first + $task_step - 1))
[ \$last -le $last ] || last=$last
threads=\${SLURM_CPUS_PER_TASK:-1}
$(q "$bin") denoise $(q "$out") -o $(q "$out/denoised") --frames \$first-\$last --temporal $temporal --threads \$threads --skip-existing
rc=\$?
status=$(q "$out/logs/status")/denoise_\${SLURM_ARRAY_JOB_ID}_\$first.rc
echo "\$rc \$first-\$last \$(hostname)" > "\$status.tmp.\$\$" && mv -f "\$status.tmp.\$\$" "\$status"
exit \$rc
EOF
)

sb=(sbatch --parsable --job-name="gt-$(basename "$scene" .json)" --array="$array_spec"
    --cpus-per-task="$cpus" --ntasks=1 --chdir="$out" --output="$out/logs/%A_%a.log")
[ -n "$partition" ] && sb+=(--partition="$partition")
[ -n "$time_limit" ] && sb+=(--time="$time_limit")
[ $wait = 1 ] && sb+=(--wait)

# The denoise array: the same chunks; afterok on an array job waits for every task of it.
denoise_sb() {  # denoise_sb RENDER_JOB_ID
  dsb=(sbatch --parsable --job-name="gt-$(basename "$scene" .json)-denoise" --array="$array_spec"
       --cpus-per-task="$cpus" --ntasks=1 --chdir="$out" --output="$out/logs/denoise_%A_%a.log")
  [ -n "$1" ] && dsb+=(--dependency="afterok:$1")
  [ -n "$partition" ] && dsb+=(--partition="$partition")
  [ -n "$time_limit" ] && dsb+=(--time="$time_limit")
  [ $wait = 1 ] && dsb+=(--wait)
  return 0
}

if [ $dry = 1 ]; then
  printf '%q ' "${sb[@]}"; printf '<<'"'"'TASK'"'"'\n%s\nTASK\n' "$task_script"
  if [ $denoise = 1 ]; then
    denoise_sb RENDER_JOB_ID
    printf '%q ' "${dsb[@]}"; printf '<<'"'"'TASK'"'"'\n%s\nTASK\n' "$denoise_script"
  fi
  exit 0
fi

command -v sbatch >/dev/null || die "sbatch not found (is slurm-client installed?)"
mkdir -p "$out/logs/status" || die "cannot create $out/logs/status"
echo "slurm-render: frames $first-$last in $nchunks chunks of $chunk, $cpus CPUs each -> $out" >&2
sbout=$(printf '%s\n' "$task_script" | "${sb[@]}")
sbrc=$?
job=$(printf '%s\n' "$sbout" | grep -Eo '^[0-9]+' | head -n1)
[ -n "$job" ] || die "sbatch failed (exit $sbrc): $sbout"
echo "slurm-render: submitted job array $job; logs in $out/logs/${job}_<task id>.log (task id: $ids)" >&2
if [ $denoise = 1 ] && [ $wait = 0 ]; then
  denoise_sb "$job"
  djob=$(printf '%s\n' "$denoise_script" | "${dsb[@]}" | grep -Eo '^[0-9]+' | head -n1)
  [ -n "$djob" ] || die "sbatch of the denoise array failed"
  echo "slurm-render: submitted denoise array $djob (after $job); frames in $out/denoised" >&2
fi
if [ $wait = 0 ]; then
  echo "$job"
  exit 0
fi

# --wait: each task left <job>_<first>.rc; a missing one means the task never ran or was killed.
fail=0
for ((c = first; c <= last; c += chunk)); do
  e=$((c + chunk - 1)); [ $e -le $last ] || e=$last
  st="$out/logs/status/${job}_$c.rc"
  if [ ! -f "$st" ]; then
    echo "slurm-render: chunk $c-$e left no status (cancelled, timed out or killed); see $out/logs/${job}_$(task_id $c).log" >&2
    fail=1
  else
    read -r rc _ host secs < "$st"
    if [ "$rc" != 0 ]; then
      echo "slurm-render: chunk $c-$e failed on $host with exit $rc; see $out/logs/${job}_$(task_id $c).log" >&2
      fail=1
    fi
  fi
done
miss=$(missing_frames)
if [ -n "$miss" ]; then
  echo "slurm-render: $(printf '%s\n' "$miss" | wc -l) frames missing: $(printf '%s\n' "$miss" | ranges); resubmit the same command to render only those" >&2
  fail=1
fi
if [ $fail = 0 ] && [ $sbrc != 0 ]; then
  echo "slurm-render: sbatch --wait exited $sbrc" >&2
  fail=1
fi
[ $fail = 0 ] && echo "slurm-render: job $job done, all $((last - first + 1)) frames present in $out" >&2
if [ $denoise = 1 ] && [ $fail = 0 ]; then
  denoise_sb "$job"
  dout=$(printf '%s\n' "$denoise_script" | "${dsb[@]}")
  djob=$(printf '%s\n' "$dout" | grep -Eo '^[0-9]+' | head -n1)
  [ -n "$djob" ] || die "sbatch of the denoise array failed: $dout"
  for ((c = first; c <= last; c += chunk)); do
    st="$out/logs/status/denoise_${djob}_$c.rc"
    if [ ! -f "$st" ] || [ "$(cut -d' ' -f1 "$st")" != 0 ]; then
      echo "slurm-render: denoise chunk from frame $c failed or left no status; see $out/logs/denoise_${djob}_$(task_id $c).log" >&2
      fail=1
    fi
  done
  render_out=$out; out=$out/denoised
  miss=$(missing_frames); out=$render_out
  if [ -n "$miss" ]; then
    echo "slurm-render: denoised frames missing: $(printf '%s\n' "$miss" | ranges)" >&2
    fail=1
  fi
  [ $fail = 0 ] && echo "slurm-render: denoise job $djob done, frames in $out/denoised" >&2
fi
exit $fail
