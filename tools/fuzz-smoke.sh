#!/usr/bin/env bash
# Fuzz smoke run (issue 6): builds the libFuzzer targets of tests/fuzz/ with clang (preset `fuzz`,
# ASan + UBSan) and runs each over a scratch copy of its seed corpus for a while. Exit 0 if no target
# found anything, 1 on a finding (the input is kept under build-fuzz/artifacts/<target>/: copy it to
# tests/fuzz/regressions/<target>/ once fixed), 0 with a notice if clang/libFuzzer is missing.
#   tools/fuzz-smoke.sh [SECONDS_PER_TARGET] [TARGET...]     default 20 s, every target
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-20}
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || read -r -a targets <<<"$(sed -n 's/^set(GT_FUZZ_TARGETS \(.*\))$/\1/p' tests/fuzz/CMakeLists.txt)"

if ! command -v clang++-14 >/dev/null 2>&1; then
  echo "fuzz-smoke: clang++-14 not installed; skipping (apt-get install clang-14 libclang-rt-14-dev)"
  exit 0
fi
if ! ls /usr/lib/llvm-14/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a >/dev/null 2>&1; then
  echo "fuzz-smoke: libFuzzer runtime missing; skipping (apt-get install libclang-rt-14-dev)"
  exit 0
fi

launcher=()
command -v ccache >/dev/null 2>&1 &&
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
cmake --preset fuzz ${launcher[@]+"${launcher[@]}"} >/dev/null
cmake --build --preset fuzz -j"$(nproc)"

bin=build-fuzz/tests/fuzz
work=$(mktemp -d /tmp/gt-fuzz-smoke.XXXXXX)
trap 'rm -rf "$work"' EXIT
status=0
for t in "${targets[@]}"; do
  mkdir -p "$work/$t" "build-fuzz/artifacts/$t"
  cp -r "tests/fuzz/corpus/$t/." "$work/$t/"
  [ -d "tests/fuzz/regressions/$t" ] && cp -r "tests/fuzz/regressions/$t/." "$work/$t/" 2>/dev/null || true
  log="build-fuzz/artifacts/$t.log"
  set +e
  # -timeout: one input taking 10 s is a hang; -rss_limit_mb: a loader allocating > 2 GB is a finding.
  "$bin/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="build-fuzz/artifacts/$t/" "$work/$t" >"$log" 2>&1
  rc=$?
  set -e
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  if [ "$rc" -eq 0 ]; then
    echo "fuzz-smoke: $t: $runs executions in ${seconds} s, no finding"
  else
    echo "fuzz-smoke: $t: FINDING (exit $rc) after $runs executions; log $log, input in build-fuzz/artifacts/$t/"
    grep -m5 -E 'ERROR|runtime error|terminate|deadly' "$log" || true
    status=1
  fi
done
exit $status
