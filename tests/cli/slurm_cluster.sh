#!/bin/bash
# cli.slurm_cluster: starts a private one-node Slurm cluster (munged, slurmctld, slurmd) inside its own
# network/mount/pid namespace and checks tools/slurm-render.sh (issue 7): chunked array renders are
# bit-identical to a single-machine render, a failing chunk makes --wait exit non-zero, and resubmitting
# renders only the missing frames. Args: $1 gesturetrace binary, $2 source dir, $3 build dir.
# Exit 77 (skip) if it cannot run here: not root, no namespaces, Slurm/munge not installable.
# GT_FARM_SCENE overrides the scene (default: first scenes/*.json with at least 20 frames).
set -u
bin=$1 src=$2 build=$3
render_args=(--resolution 64x48 --spp 4)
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
  trap 'rm -rf "$tmp"' EXIT
  # --pid + --kill-child: if anything kills this test, the namespace's init dies and the kernel ends
  # every daemon and task inside it; the inner script also stops them itself on every exit path.
  GT_FARM_INSIDE="$tmp" unshare --net --uts --mount --pid --fork --mount-proc --kill-child \
    bash "${BASH_SOURCE[0]}" "$@"
  exit $?
fi

# ---- inside the namespaces: PID 1 of a fresh pid namespace, empty network, private mounts ----
T=$GT_FARM_INSIDE
script="$src/tools/slurm-render.sh"
[ -x "$bin" ] || fail "gesturetrace binary '$bin' not executable"
[ -f "$script" ] || fail "missing $script"

pids=()
stop_cluster() {
  local p
  for p in ${pids[@]+"${pids[@]}"}; do kill -TERM "$p" 2>/dev/null; done
  for p in ${pids[@]+"${pids[@]}"}; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null
  done
  wait 2>/dev/null
}
on_exit() {
  local rc=$?
  if [ $rc != 0 ] && [ $rc != 77 ]; then
    log "daemon logs (tail):"; tail -n 15 "$T"/log/*.log 2>/dev/null | sed 's/^/  /'
    for l in "$T"/out*/logs/*.log; do [ -f "$l" ] && { echo "  --- $l"; tail -n 5 "$l" | sed 's/^/  /'; }; done
  fi
  stop_cluster
  exit $rc
}
trap on_exit EXIT

# Network: lo plus a second loopback address for the node; the node's name resolves through a
# private /etc/hosts bind-mounted in this mount namespace only.
ip link set lo up && ip addr add 127.0.0.2/8 dev lo || fail "cannot configure lo"
hostname gtfarm || fail "cannot set hostname"
mkdir -p "$T/etc" "$T/munge" "$T/state" "$T/spool" "$T/log"
printf '127.0.0.1 localhost\n127.0.0.2 gtfarm\n' > "$T/etc/hosts"
mount --bind "$T/etc/hosts" /etc/hosts || fail "cannot bind-mount /etc/hosts"
chmod 0755 "$T" "$T/munge"   # munged refuses a socket directory that is not 0755

head -c 1024 /dev/urandom > "$T/munge/munge.key" && chmod 0400 "$T/munge/munge.key"
sock="$T/munge/munge.socket.2"
munged -F --force --key-file="$T/munge/munge.key" --socket="$sock" --pid-file="$T/munge/munged.pid" \
  --log-file="$T/log/munged.log" --seed-file="$T/munge/munged.seed" > "$T/log/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [ -S "$sock" ] && break; sleep 0.1; done
munge -n -S "$sock" | unmunge -S "$sock" >/dev/null || fail "munged does not answer on $sock"

cat > "$T/slurm.conf" <<EOF
ClusterName=gtfarm
SlurmctldHost=gtfarm
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$sock
SlurmUser=root
SlurmdUser=root
StateSaveLocation=$T/state
SlurmdSpoolDir=$T/spool
SlurmctldPidFile=$T/slurmctld.pid
SlurmdPidFile=$T/slurmd.pid
SlurmctldLogFile=$T/log/slurmctld.log
SlurmdLogFile=$T/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/filetxt
JobCompLoc=$T/log/jobcomp.txt
SchedulerType=sched/builtin
SchedulerParameters=batch_sched_delay=0
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
ReturnToService=2
NodeName=gtfarm NodeAddr=127.0.0.2 CPUs=2 State=UNKNOWN
PartitionName=farm Nodes=gtfarm Default=YES MaxTime=INFINITE State=UP
EOF
export SLURM_CONF="$T/slurm.conf"
slurmctld -D -i > "$T/log/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D > "$T/log/slurmd.out" 2>&1 &
pids+=($!)
up=0
for _ in $(seq 60); do
  state=$(timeout 5 sinfo -h -n gtfarm -o %t 2>/dev/null)
  [ "$state" = idle ] && { up=1; break; }
  sleep 0.5
done
[ $up = 1 ] || fail "node gtfarm never became idle (state '${state:-none}')"
log "cluster up: $(timeout 5 sinfo -h -o '%P %D nodes %c CPUs %t')"

# ---- the scene: at least 20 frames ----
frame_count() { local r; r=$("$bin" render "$1" --list-frames 2>/dev/null | tr -d '[:space:]') || return 1
                [[ $r =~ ^1-([0-9]+)$ ]] && echo "${BASH_REMATCH[1]}"; }
scene=${GT_FARM_SCENE:-}
if [ -z "$scene" ]; then
  for s in "$src"/scenes/*.json; do
    n=$(frame_count "$s") && [ "$n" -ge 20 ] && { scene=$s; break; }
  done
  [ -n "$scene" ] || { log "SKIP: no scenes/*.json with at least 20 frames"; exit 77; }
fi
n=$(frame_count "$scene") || fail "'$bin render $scene --list-frames' did not print 1-N"
[ "$n" -ge 20 ] || fail "scene $scene has only $n frames, need 20"
log "scene $scene, frames 1-$n, chunks of $chunk, render args ${render_args[*]}"

# ---- reference: the whole sequence on one machine, outside Slurm ----
t0=$(date +%s.%N)
"$bin" render "$scene" -o "$T/ref" --frames "1-$n" --threads 2 "${render_args[@]}" > "$T/log/ref.out" 2>&1 \
  || fail "single-machine render failed: $(tail -n 3 "$T/log/ref.out")"
t1=$(date +%s.%N)
mapfile -t names < <(cd "$T/ref" && ls)
[ ${#names[@]} = "$n" ] || fail "reference render wrote ${#names[@]} files, expected $n: ${names[*]}"
log "reference render: $n frames in $(awk -v a=$t0 -v b=$t1 'BEGIN{printf "%.1f", b-a}') s"

same_as_ref() {  # $1 = folder: exactly the reference's frame files, each byte-identical
  local d=$1 f got
  got=$(cd "$d" && find . -maxdepth 1 -type f | wc -l)
  [ "$got" = "$n" ] || { echo "$d has $got files, expected $n: $(cd "$d" && ls | tr '\n' ' ')"; return 1; }
  for f in "${names[@]}"; do cmp -s "$T/ref/$f" "$d/$f" || { echo "$d/$f differs from the reference"; return 1; }; done
}

# dry-run prints the array over first frames with step = chunk and submits nothing
dry=$("$script" "$scene" -o "$T/dry" --chunk $chunk --gesturetrace "$bin" --dry-run "${render_args[@]}") \
  || fail "--dry-run failed"
grep -q -- "--array=1-$n:$chunk" <<< "$dry" || fail "--dry-run lacks --array=1-$n:$chunk: $dry"
[ ! -e "$T/dry" ] || fail "--dry-run created its output folder"

# ---- 1: chunked farm render == single-machine render ----
t0=$(date +%s.%N)
"$script" "$scene" -o "$T/out" --chunk $chunk --cpus-per-task 1 --wait --gesturetrace "$bin" \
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
"$script" "$scene" -o "$T/out2" --chunk $chunk --cpus-per-task 1 --wait --gesturetrace "$bin" \
  "${render_args[@]}" > "$T/log/farm2.out" 2>&1
rc=$?
[ $rc = 1 ] || fail "--wait with a failing frame exited $rc, expected 1: $(cat "$T/log/farm2.out")"
grep -q "chunk 7-12 failed" "$T/log/farm2.out" || fail "failed chunk 7-12 not reported: $(cat "$T/log/farm2.out")"
grep -q "frames missing: 8" "$T/log/farm2.out" || fail "missing frame 8 not reported: $(cat "$T/log/farm2.out")"
log "failing chunk reported, --wait exited 1"

# ---- 3: resubmitting the same command renders only what is missing ----
rmdir "$T/out2/$bad"
before=$(cd "$T/out2" && for f in "${names[@]}"; do [ -f "$f" ] && stat -c '%n %i %Y' "$f"; done)
"$script" "$scene" -o "$T/out2" --chunk $chunk --cpus-per-task 1 --wait --gesturetrace "$bin" \
  "${render_args[@]}" > "$T/log/farm3.out" 2>&1 || fail "resubmit failed: $(cat "$T/log/farm3.out")"
msg=$(same_as_ref "$T/out2") || fail "after resubmit: $msg"
after=$(cd "$T/out2" && while read -r f _; do stat -c '%n %i %Y' "$f"; done <<< "$before")
[ "$before" = "$after" ] || fail "resubmit rewrote frames that already existed"
log "resubmit rendered only the missing frames; all $n identical to the reference"
"$script" "$scene" -o "$T/out2" --gesturetrace "$bin" --check >/dev/null || fail "--check reports missing frames"
log "PASS"
exit 0
