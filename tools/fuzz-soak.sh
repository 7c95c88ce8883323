#!/usr/bin/env bash
# Deep fuzzing (issue 18): runs the libFuzzer targets of tests/fuzz/ (preset `fuzz`: clang-14, ASan +
# UBSan) at nice 19 over a work corpus seeded from tests/fuzz/corpus/<target>/ and regressions/<target>/
# (kept between runs under build-fuzz/soak/; a finding restarts the target, the soak goes on).
#   tools/fuzz-soak.sh SECONDS [TARGET...]      every target (default: all) SECONDS of wall time
#   tools/fuzz-soak.sh --goal N [TARGET...]     every target until its total reaches N executions
#                                               (issue 18: --goal 10000000), fastest targets first
#                                               (targets with no measured rate last, in the order given)
#   tools/fuzz-soak.sh --report [N]             totals per target from tests/fuzz/soak-totals.tsv and
#                                               the CPU hours each still needs to reach N (default 10 M)
#   FUZZ_JOBS=J        J fuzzer processes at a time (default 1: the machine is shared; an idle 2-core
#                      night: 2). With fewer targets left than J, a target runs J/targets processes on
#                      one work corpus (libFuzzer reloads the finds of the others every second).
#   FUZZ_STOP_AT=HH:MM no run goes past this time of day (the soak ends there; what ran is recorded)
#   FUZZ_NO_MERGE=1    skip the corpus minimisation     FUZZ_NICE=N   niceness (default 19)
# Every target's executions, CPU seconds (user + sys of the fuzzer process: on a shared machine that is
# what it got, whatever the load) and wall seconds are appended to tests/fuzz/soak-totals.tsv with the
# date, load and commit, so totals add up across machines and sessions: commit that file. In --goal mode
# each target gets its remaining executions (-runs) and an expected CPU budget from its measured rate
# (executions / CPU s over its earlier rows; the plan is printed first).
# Then the work corpus is minimised into tests/fuzz/corpus/<target>/ with -merge=1 (only inputs that add
# coverage are added; the shipped seeds stay), and any crash, leak, timeout or out-of-memory input is
# copied to tests/fuzz/regressions/<target>/ (replayed by every normal build, ctest fuzz.replay.<target>).
# CI keeps the short tools/fuzz-smoke.sh run; this is for nights and idle machines.
set -euo pipefail
cd "$(dirname "$0")/.."
usage() { sed -n '2,25p' "$0"; exit 2; }
[ $# -ge 1 ] || usage
totals=tests/fuzz/soak-totals.tsv
all=$(sed -n 's/^set(GT_FUZZ_TARGETS \(.*\))$/\1/p' tests/fuzz/CMakeLists.txt)

# Per target: total executions, and executions and CPU seconds over the rows whose CPU was measured.
# Prints "target executions measured_executions cpu_seconds".
sums() {
  awk -F'\t' '!/^#/ && NF >= 4 { e[$2] += $3; if ($4 != "-") { me[$2] += $3; c[$2] += $4 } }
              END { for (t in e) printf "%s %d %d %.1f\n", t, e[t], me[t], c[t] }' "$totals"
}
total_of() { sums | awk -v t="$1" '$1 == t { print $2; f = 1 } END { if (!f) print 0 }'; }
rate_of() { sums | awk -v t="$1" '$1 == t && $4 > 0 { printf "%.1f", $3 / $4; f = 1 } END { if (!f) print 0 }'; }

mode=time goal=0 seconds=0
case $1 in
  --report)
    goal=${2:-10000000}
    printf '%-18s %12s %10s %12s %10s %14s\n' target executions "CPU s" "exec/CPU-s" "to go" "CPU h to go"
    for t in $all; do
      e=$(total_of "$t") r=$(rate_of "$t") c=$(sums | awk -v t="$t" '$1 == t { print $4 }')
      awk -v t="$t" -v e="$e" -v r="$r" -v c="${c:-0}" -v g="$goal" 'BEGIN {
        left = g - e; if (left < 0) left = 0
        printf "%-18s %12d %10.0f %12.0f %10d %14s\n", t, e, c, r, left, (r > 0 ? sprintf("%.2f", left / r / 3600) : "?") }'
    done
    exit 0;;
  --goal)
    [ $# -ge 2 ] && [[ $2 =~ ^[1-9][0-9]*$ ]] || usage
    mode=goal goal=$2
    shift 2;;
  *)
    [[ $1 =~ ^[1-9][0-9]*$ ]] || { echo "fuzz-soak: SECONDS must be a positive integer" >&2; exit 2; }
    seconds=$1
    shift;;
esac
targets=("$@")
[ ${#targets[@]} -gt 0 ] || read -r -a targets <<<"$all"
jobs=${FUZZ_JOBS:-1}
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "fuzz-soak: FUZZ_JOBS must be a positive integer" >&2; exit 2; }
stop_epoch=0
if [ -n "${FUZZ_STOP_AT:-}" ]; then
  stop_epoch=$(date -d "$FUZZ_STOP_AT" +%s) || exit 2
  [ "$stop_epoch" -gt "$(date +%s)" ] || { echo "fuzz-soak: FUZZ_STOP_AT $FUZZ_STOP_AT has passed" >&2; exit 2; }
fi

if ! command -v clang++-14 >/dev/null 2>&1 ||
   ! ls /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "fuzz-soak: clang-14 with libFuzzer is needed (apt-get install clang-14 libclang-rt-14-dev)" >&2
  exit 2
fi
launcher=()
command -v ccache >/dev/null 2>&1 &&
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
bin=build-fuzz/tests/fuzz
soak=build-fuzz/soak
mkdir -p "$soak"
# One soak at a time: soaks share the work corpora, the per-process logs and the summary (a second one
# truncated the first's logs and lost its counts), and a second build would replace running binaries.
exec 9>"$soak.lock"
flock -n 9 || { echo "fuzz-soak: another soak is running (lock $soak.lock); one at a time" >&2; exit 2; }

cmake --preset fuzz ${launcher[@]+"${launcher[@]}"} >/dev/null
nice -n "${FUZZ_NICE:-19}" cmake --build --preset fuzz -j"${FUZZ_BUILD_JOBS:-1}"
# quarantine_size_mb=64: ASan holds freed memory back to catch a use after free; its default 256 MB kept
# every execution touching fresh pages (kernel time), and 64 MB is still many executions' worth here.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1:quarantine_size_mb=64}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/fuzz/lsan.supp}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}
commit=$(git describe --always --dirty --abbrev=10 2>/dev/null || echo unknown)
[ -f "$totals" ] || printf '# date_utc\ttarget\texecutions\tcpu_s\twall_s\tprocesses\tload_avg\tcommit\tnote\n' >"$totals"

# One fuzzer process: plain libFuzzer (fork mode measured 7x fewer executions here: each job restarts
# and re-reads the corpus), restarted after a finding until its time or runs are used.
# -rss_limit_mb/-malloc_limit_mb: a loader allocating more than 2 GB is a finding; -timeout: 10 s for
# one input is a hang (wall-clock: see the timeout check below). Prints "executions cpu_s".
fuzz_process() {
  local t=$1 id=$2 wall=$3 runs=$4 work=$soak/$1/corpus art=$soak/$1/artifacts log=$soak/$1.$2.log
  local dict=()
  [ -f "tests/fuzz/$t.dict" ] && dict=(-dict="tests/fuzz/$t.dict")
  local end=$((SECONDS + wall)) done_runs=0 cpu=0 left n rc limit
  : >"$log"
  while :; do
    left=$((end - SECONDS))
    [ "$stop_epoch" -eq 0 ] || [ $((stop_epoch - $(date +%s))) -ge "$left" ] || left=$((stop_epoch - $(date +%s)))
    [ "$left" -ge 5 ] || break
    limit=()
    if [ "$runs" -gt 0 ]; then
      [ "$runs" -gt "$done_runs" ] || break
      limit=(-runs=$((runs - done_runs)))
    fi
    set +e
    /usr/bin/time -f '%U %S' -o "$log.cpu" nice -n "${FUZZ_NICE:-19}" "$bin/fuzz_$t" -max_total_time="$left" \
      ${limit[@]+"${limit[@]}"} -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 -print_final_stats=1 \
      -artifact_prefix="$art/" ${dict[@]+"${dict[@]}"} "$work" >"$log.part" 2>&1
    rc=$?
    set -e
    # -a: a log can hold bytes that make grep call it binary and print no match.
    n=$(grep -ao 'stat::number_of_executed_units: *[0-9]*' "$log.part" | grep -o '[0-9]*$' | tail -1)
    [ -n "$n" ] || n=$(grep -aoE '^#[0-9]+' "$log.part" | tail -1 | tr -d '#')
    done_runs=$((done_runs + ${n:-0}))
    cpu=$(awk -v c="$cpu" '{ for (i = 1; i <= NF; ++i) if ($i ~ /^[0-9.]+$/) s += $i } END { print c + s }' "$log.cpu")
    cat "$log.part" >>"$log"
    [ "$rc" -eq 0 ] && break  # the time or runs are used up, no finding
  done
  rm -f "$log.part" "$log.cpu"
  echo "$done_runs $cpu"
}

soak_one() {
  local t=$1 left=$2 work=$soak/$1/corpus art=$soak/$1/artifacts
  mkdir -p "$work" "$art" "tests/fuzz/regressions/$t"
  cp -rn "tests/fuzz/corpus/$t/." "$work/" 2>/dev/null || true
  cp -rn "tests/fuzz/regressions/$t/." "$work/" 2>/dev/null || true
  rm -f "$work/README.md"
  local wall=$seconds runs=0
  if [ "$mode" = goal ]; then
    wall=$((7 * 24 * 3600))  # runs end the process; FUZZ_STOP_AT or the week ends it otherwise
    runs=$(( (left + per - 1) / per ))
  fi
  local load0 start=$SECONDS i pids=() out=()
  load0=$(cut -d' ' -f1 /proc/loadavg)
  for ((i = 0; i < per; ++i)); do
    out+=("$soak/$t.$i.result")
    fuzz_process "$t" "$i" "$wall" "$runs" >"$soak/$t.$i.result" &
    pids+=($!)
  done
  for i in "${pids[@]}"; do wait "$i" || true; done
  local execs=0 cpu=0 e c f
  for f in "${out[@]}"; do
    read -r e c <"$f" || { e=0; c=0; }
    execs=$((execs + e))
    cpu=$(awk -v a="$cpu" -v b="$c" 'BEGIN { print a + b }')
    rm -f "$f"
  done
  local wall_used=$((SECONDS - start))
  [ "$execs" -gt 0 ] &&
    printf '%s\t%s\t%d\t%.1f\t%d\t%d\t%s-%s\t%s\t%s\n' "$(date -u +%Y-%m-%dT%H:%MZ)" "$t" "$execs" "$cpu" \
      "$wall_used" "$per" "$load0" "$(cut -d' ' -f1 /proc/loadavg)" "$commit" \
      "nice ${FUZZ_NICE:-19}, $(nproc) cores, FUZZ_JOBS=$jobs" >>"$totals"
  # Findings move to regressions/ (the artifacts folder starts empty next time); an input already kept
  # there (same content hash name) is not counted again.
  local found=0
  for f in "$art"/crash-* "$art"/leak-* "$art"/timeout-* "$art"/oom-* "$art"/slow-unit-*; do
    [ -e "$f" ] || continue
    case $f in *slow-unit-*) rm -f "$f"; continue;; esac
    if [ -e "tests/fuzz/regressions/$t/$(basename "$f")" ]; then rm -f "$f"; continue; fi
    # libFuzzer's -timeout is wall-clock: at nice 19 on a loaded machine a process can wait 10 s for
    # a core. A timeout input that replays alone within 2 CPU seconds is such a wait, not a hang.
    case $f in *timeout-*)
      local rcpu
      /usr/bin/time -f %U -o "$art/replay.cpu" timeout 120 "$bin/fuzz_$t" -runs=1 "$f" >/dev/null 2>&1 || true
      rcpu=$(tail -1 "$art/replay.cpu" 2>/dev/null)
      if awk -v c="${rcpu:-99}" 'BEGIN { exit !(c < 2) }'; then
        echo "fuzz-soak: $t: $(basename "$f") replays in ${rcpu} s of CPU: a wait for a core under load, not kept"
        rm -f "$f"
        continue
      fi;;
    esac
    mv "$f" "tests/fuzz/regressions/$t/"
    found=$((found + 1))
  done
  local rate
  rate=$(awk -v e="$execs" -v c="$cpu" 'BEGIN { print (c > 0 ? int(e / c) : 0) }')
  echo "fuzz-soak: $t: $execs executions in $wall_used s wall, $cpu CPU s ($rate exec/CPU-s, $per process(es))," \
    "$(total_of "$t") in total; findings: $found"
}

# Order and plan. --goal: fastest targets (most executions per CPU second over their earlier rows) first,
# so the most targets reach the goal in a given night; targets already there are left out; targets with
# no measured rate come last (their -runs still stop them at the goal).
make_plan() {
  plan=()
  local t left r
  for t in "${targets[@]}"; do
    [ -x "$bin/fuzz_$t" ] || { echo "fuzz-soak: no target $t" >&2; exit 2; }
    if [ "$mode" = goal ]; then
      left=$((goal - $(total_of "$t")))
      r=$(rate_of "$t")
      if [ "$left" -le 0 ]; then echo "fuzz-soak: $t: at $(total_of "$t") executions, goal reached"; continue; fi
      plan+=("$r $t $left")
    else
      plan+=("0 $t 0")
    fi
  done
  [ ${#plan[@]} -gt 0 ] || return 0
  mapfile -t plan < <(printf '%s\n' "${plan[@]}" | sort -s -k1,1gr)  # SECONDS mode: the order given
  # Processes per target: with fewer targets than jobs, the spare slots go to the same targets.
  per=$(( jobs > ${#plan[@]} ? jobs / ${#plan[@]} : 1 ))
}

run_plan() {
  export mode seconds per
  printf '%s\n' "${plan[@]}" | awk '{ print $2, $3 }' |
    xargs -P "$(( jobs / per > 0 ? jobs / per : 1 ))" -L1 bash -c 'soak_one "$0" "$1"' | tee -a "$soak.summary" || status=1
}

export -f fuzz_process soak_one sums total_of
export goal bin soak totals commit jobs stop_epoch
status=0
: >"$soak.summary"
make_plan
[ ${#plan[@]} -gt 0 ] || exit 0
if [ "$mode" = goal ]; then
  cpu_h=0
  for p in "${plan[@]}"; do
    read -r r t left <<<"$p"
    h=$(awk -v l="$left" -v r="$r" 'BEGIN { print (r > 0 ? sprintf("%.2f", l / r / 3600) : "?") }')
    echo "fuzz-soak: plan: $t: $left executions to go at $r exec/CPU-s: $h CPU hours"
    cpu_h=$(awk -v a="$cpu_h" -v h="$h" 'BEGIN { print ((h == "?" || a == "?") ? "?" : a + h) }')
  done
  echo "fuzz-soak: plan: $cpu_h CPU hours in all; on $jobs idle cores about $(awk -v h="$cpu_h" -v j="$jobs" \
    'BEGIN { print (h == "?" ? "?" : sprintf("%.1f", h / j)) }') hours"
fi
run_plan

if [ -z "${FUZZ_NO_MERGE:-}" ]; then
  for t in "${targets[@]}"; do
    grep -q "^fuzz-soak: $t: [1-9]" "$soak.summary" || continue  # did not run (goal reached, or stopped)
    # Minimise: add to the shipped corpus only the inputs that add coverage to it (libFuzzer -merge=1).
    before=$(ls "tests/fuzz/corpus/$t" | wc -l)
    nice -n "${FUZZ_NICE:-19}" "$bin/fuzz_$t" -merge=1 -timeout=10 -rss_limit_mb=2048 "tests/fuzz/corpus/$t" \
      "$soak/$t/corpus" >"$soak/$t.merge.log" 2>&1 || echo "fuzz-soak: $t: merge failed, see $soak/$t.merge.log"
    # The work corpus holds the regression inputs too: they stay in regressions/ only.
    for r in "tests/fuzz/regressions/$t"/*; do
      [ -f "$r" ] || continue
      h=$(sha1sum "$r" | cut -d' ' -f1)
      [ -f "tests/fuzz/corpus/$t/$h" ] && cmp -s "$r" "tests/fuzz/corpus/$t/$h" && rm -f "tests/fuzz/corpus/$t/$h"
    done
    echo "fuzz-soak: $t: corpus $before -> $(ls "tests/fuzz/corpus/$t" | wc -l) files"
  done
fi
grep -q 'findings: [1-9]' "$soak.summary" && status=1
echo "fuzz-soak: totals in $totals (tools/fuzz-soak.sh --report); new corpus entries and regression inputs" \
  "are under tests/fuzz/ (git status); commit them."
exit $status
