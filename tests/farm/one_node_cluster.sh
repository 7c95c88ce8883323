# one_node_cluster.sh: sourced by tests/cli/slurm_cluster.sh and tests/farm/measure_scaling.sh. Starts
# a private one-node Slurm cluster (munged, slurmctld, slurmd, no systemd, no slurmdbd) for farm tests.
# Call farm_cluster_start only as root inside fresh namespaces
# (unshare --net --uts --mount --pid --fork --mount-proc): it renames the host, adds 127.0.0.2 to lo and
# bind-mounts a private /etc/hosts, none of which may leak to the real machine.

farm_cluster_pids=()

# slurmd 22.05 initialises a cgroup plugin even with proctrack/linuxproc and task/none, chosen by what
# /sys/fs/cgroup holds: cgroup2 selects cgroup/v2, which is fatal ("Hybrid mode is not supported") when
# the process also sits in v1 hierarchies (/proc/self/cgroup lists more than "0::"); a tmpfs selects
# cgroup/v1, which needs /sys/fs/cgroup/systemd. A one-node test cluster needs no controllers, so in this
# test's own mount namespace: keep a booted pure-v2 or v1/hybrid layout; otherwise (a chroot without
# /sys/fs/cgroup, or cgroup2 there on a hybrid host) mount a tmpfs with one controller-less v1 hierarchy,
# and cgroup2 only if even that cannot be mounted.
farm_cgroup_layout() {
  local fs v1
  fs=$(stat -f -c %T /sys/fs/cgroup 2>/dev/null)
  v1=$(grep -vc '^0::' /proc/self/cgroup 2>/dev/null)
  if [ "$fs" = cgroup2fs ] && [ "${v1:-0}" = 0 ]; then return 0; fi
  if [ "$fs" = tmpfs ] && [ "$(stat -f -c %T /sys/fs/cgroup/systemd 2>/dev/null)" = cgroupfs ]; then return 0; fi
  mkdir -p /sys/fs/cgroup 2>/dev/null
  if mount -t tmpfs gt-cgroup /sys/fs/cgroup 2>/dev/null && mkdir -p /sys/fs/cgroup/systemd &&
     mount -t cgroup -o none,name=systemd gt-cgroup /sys/fs/cgroup/systemd 2>/dev/null; then
    return 0
  fi
  mount -t cgroup2 cgroup2 /sys/fs/cgroup 2>/dev/null ||
    echo "note: no cgroup file system and none could be mounted" >&2
}

# farm_cluster_start DIR CPUS: config and state under DIR; exports SLURM_CONF; returns 1 with a message.
farm_cluster_start() {
  local T=$1 cpus=$2 sock state=""
  ip link set lo up && ip addr add 127.0.0.2/8 dev lo || { echo "cannot configure lo" >&2; return 1; }
  hostname gtfarm || { echo "cannot set hostname" >&2; return 1; }
  mkdir -p "$T/etc" "$T/munge" "$T/state" "$T/spool" "$T/log"
  # Without an address for the node name, slurmd and slurmctld fail name resolution.
  printf '127.0.0.1 localhost\n127.0.0.2 gtfarm\n' > "$T/etc/hosts"
  mount --bind "$T/etc/hosts" /etc/hosts || { echo "cannot bind-mount /etc/hosts" >&2; return 1; }
  chmod 0755 "$T" "$T/munge"   # munged refuses a socket directory that is not 0755

  head -c 1024 /dev/urandom > "$T/munge/munge.key" && chmod 0400 "$T/munge/munge.key"
  sock="$T/munge/munge.socket.2"
  munged -F --force --key-file="$T/munge/munge.key" --socket="$sock" --pid-file="$T/munge/munged.pid" \
    --log-file="$T/log/munged.log" --seed-file="$T/munge/munged.seed" > "$T/log/munged.out" 2>&1 &
  farm_cluster_pids+=($!)
  for _ in $(seq 50); do [ -S "$sock" ] && break; sleep 0.1; done
  munge -n -S "$sock" | unmunge -S "$sock" >/dev/null || { echo "munged does not answer on $sock" >&2; return 1; }

  sed -e "s|@DIR@|$T|g" -e "s|@CPUS@|$cpus|g" "$(dirname "${BASH_SOURCE[0]}")/slurm.conf.in" > "$T/slurm.conf"
  export SLURM_CONF="$T/slurm.conf"
  slurmctld -D -i > "$T/log/slurmctld.out" 2>&1 &
  farm_cluster_pids+=($!)
  farm_cgroup_layout
  slurmd -D > "$T/log/slurmd.out" 2>&1 &
  farm_cluster_pids+=($!)
  for _ in $(seq 60); do
    state=$(timeout 5 sinfo -h -n gtfarm -o %t 2>/dev/null)
    [ "$state" = idle ] && return 0
    sleep 0.5
  done
  echo "node gtfarm never became idle (state '${state:-none}')" >&2
  # No cgroup file system at all (a chroot that cannot mount one): the machine cannot host slurmd.
  if grep -q 'No filesystem mounted on /sys/fs/cgroup' "$T/log/slurmd.log" 2>/dev/null; then return 77; fi
  return 1
}

# farm_cluster_stop: TERM, then KILL after 5 s, every daemon farm_cluster_start launched.
farm_cluster_stop() {
  local p
  for p in ${farm_cluster_pids[@]+"${farm_cluster_pids[@]}"}; do kill -TERM "$p" 2>/dev/null; done
  for p in ${farm_cluster_pids[@]+"${farm_cluster_pids[@]}"}; do
    for _ in $(seq 50); do kill -0 "$p" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$p" 2>/dev/null
  done
  wait 2>/dev/null
  farm_cluster_pids=()
}
