#!/usr/bin/env bash
# Deep fuzzing (issue 18): runs each libFuzzer target of tests/fuzz/ (preset `fuzz`: clang-14, ASan +
# UBSan) for SECONDS, on one job per target at nice 19, over a work corpus seeded from
# tests/fuzz/corpus/<target>/ and regressions/<target>/ (kept between runs under build-fuzz/soak/, so
# soaks add up; a finding restarts the target, the soak goes on). Then:
#   - the work corpus is minimised into tests/fuzz/corpus/<target>/ with -merge=1 (only inputs that add
#     coverage are added; the shipped seeds stay), ready to commit;
#   - any crash, leak, timeout or out-of-memory input is copied to tests/fuzz/regressions/<target>/,
#     where every normal build replays it (ctest fuzz.replay.<target>) once it is fixed;
#   - a line per target reports executions, exec/s and the total kept in build-fuzz/soak/<target>.total
#     (issue 18 asks for 10 million executions per target in total).
# CI keeps the short tools/fuzz-smoke.sh run; this is for nights and idle machines.
#   tools/fuzz-soak.sh SECONDS_PER_TARGET [TARGET...]     (default: every target)
#   FUZZ_JOBS=N   targets run N at a time (default 1: the machine is shared)
#   FUZZ_NO_MERGE=1  skip the corpus minimisation
set -euo pipefail
cd "$(dirname "$0")/.."
[ $# -ge 1 ] || { sed -n '2,17p' "$0"; exit 2; }
seconds=$1
shift
[[ $seconds =~ ^[1-9][0-9]*$ ]] || { echo "fuzz-soak: SECONDS must be a positive integer" >&2; exit 2; }
all=$(sed -n 's/^set(GT_FUZZ_TARGETS \(.*\))$/\1/p' tests/fuzz/CMakeLists.txt)
targets=("$@")
[ ${#targets[@]} -gt 0 ] || read -r -a targets <<<"$all"
jobs=${FUZZ_JOBS:-1}

if ! command -v clang++-14 >/dev/null 2>&1 ||
   ! ls /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "fuzz-soak: clang-14 with libFuzzer is needed (apt-get install clang-14 libclang-rt-14-dev)" >&2
  exit 2
fi
cmake --preset fuzz >/dev/null
nice -n 19 cmake --build --preset fuzz -j"${FUZZ_BUILD_JOBS:-1}"

bin=build-fuzz/tests/fuzz
soak=build-fuzz/soak
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$PWD/tests/fuzz/lsan.supp}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-halt_on_error=1:print_stacktrace=1}

soak_one() {
  local t=$1 work=$soak/$1/corpus art=$soak/$1/artifacts log=$soak/$1.log
  mkdir -p "$work" "$art" "tests/fuzz/regressions/$t"
  cp -rn "tests/fuzz/corpus/$t/." "$work/" 2>/dev/null || true
  cp -rn "tests/fuzz/regressions/$t/." "$work/" 2>/dev/null || true
  rm -f "$work/README.md"
  local dict=()
  [ -f "tests/fuzz/$t.dict" ] && dict=(-dict="tests/fuzz/$t.dict")
  # Plain (non-fork) libFuzzer runs, restarted after a finding until the time is used: fork mode
  # measured 7x fewer executions here (each job restarts and re-reads the corpus).
  # -rss_limit_mb/-malloc_limit_mb: a loader allocating more than 2 GB is a finding; -timeout: 10 s for
  # one input is a hang.
  local end=$((SECONDS + seconds)) runs=0 left n rc
  : >"$log"
  while :; do
    left=$((end - SECONDS))
    [ "$left" -ge 5 ] || break
    set +e
    nice -n 19 "$bin/fuzz_$t" -max_total_time="$left" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$art/" ${dict[@]+"${dict[@]}"} "$work" >"$log.part" 2>&1
    rc=$?
    set -e
    n=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log.part" | grep -o '[0-9]*$' | tail -1)
    [ -n "$n" ] || n=$(grep -oE '^#[0-9]+' "$log.part" | tail -1 | tr -d '#')
    runs=$((runs + ${n:-0}))
    cat "$log.part" >>"$log"
    [ "$rc" -eq 0 ] && break  # the time is used up, no finding
  done
  rm -f "$log.part"
  local rate=$((runs / seconds))
  local total=$(( $(cat "$soak/$t.total" 2>/dev/null || echo 0) + runs ))
  echo "$total" >"$soak/$t.total"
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
      local cpu
      /usr/bin/time -f %U -o "$art/replay.cpu" timeout 120 "$bin/fuzz_$t" -runs=1 "$f" >/dev/null 2>&1 || true
      cpu=$(tail -1 "$art/replay.cpu" 2>/dev/null)
      if awk -v c="${cpu:-99}" 'BEGIN { exit !(c < 2) }'; then
        echo "fuzz-soak: $t: $(basename "$f") replays in ${cpu} s of CPU: a wait for a core under load, not kept"
        rm -f "$f"
        continue
      fi;;
    esac
    mv "$f" "tests/fuzz/regressions/$t/"
    found=$((found + 1))
  done
  echo "fuzz-soak: $t: $runs executions in ${seconds} s ($rate exec/s), $total in total; findings: $found"
}

export -f soak_one
export seconds bin soak
status=0
printf '%s\n' "${targets[@]}" | xargs -P "$jobs" -I{} bash -c 'soak_one {}' | tee "$soak.summary" || status=1

if [ -z "${FUZZ_NO_MERGE:-}" ]; then
  for t in "${targets[@]}"; do
    # Minimise: add to the shipped corpus only the inputs that add coverage to it (libFuzzer -merge=1).
    before=$(ls "tests/fuzz/corpus/$t" | wc -l)
    nice -n 19 "$bin/fuzz_$t" -merge=1 -timeout=10 -rss_limit_mb=2048 "tests/fuzz/corpus/$t" "$soak/$t/corpus" \
      >"$soak/$t.merge.log" 2>&1 || echo "fuzz-soak: $t: merge failed, see $soak/$t.merge.log"
    echo "fuzz-soak: $t: corpus $before -> $(ls "tests/fuzz/corpus/$t" | wc -l) files"
  done
fi
grep -q 'findings: [1-9]' "$soak.summary" && status=1
echo "fuzz-soak: new corpus entries and regression inputs are under tests/fuzz/ (git status); commit them."
exit $status
