#!/usr/bin/env bash
# Installs what is missing (Debian 12 packages, as root), then configures and builds into build/.
#   tools/bootstrap.sh           the renderer: libraries and the gesturetrace command
#   tools/bootstrap.sh --tests   also what the test suite needs (glTF validator runtime, Slurm, Blender)
# Idempotent: packages already installed are not touched and apt-get update runs only when needed.
set -euo pipefail
cd "$(dirname "$0")/.."

with_tests=0
build_type=Release
build_dir=build
for a in "$@"; do
  case "$a" in
    --tests) with_tests=1 ;;
    --debug) build_type=Debug ;;
    --build-dir=*) build_dir=${a#*=} ;;
    -h|--help) sed -n '2,5p' "$0"; exit 0 ;;
    *) echo "bootstrap.sh: unknown option $a" >&2; exit 2 ;;
  esac
done

pkgs=(cmake g++ make libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev libimath-dev
      libtinygltf-dev nlohmann-json3-dev libtbb-dev libcli11-dev libgtest-dev libgmock-dev libbenchmark-dev
      fonts-dejavu-core)
if [ "$with_tests" = 1 ]; then
  # Slurm for the farm test; clang + its runtime for the fuzz smoke run; Blender for the
  # Cycles comparison and import checks; node for the Khronos glTF validator.
  pkgs+=(slurmctld slurmd slurm-client munge iproute2 util-linux procps clang libclang-rt-14-dev
         blender python3-numpy)
  command -v node >/dev/null 2>&1 || pkgs+=(nodejs npm)
fi

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "bootstrap.sh: missing packages (${missing[*]}); run as root or install them with apt-get" >&2
    exit 2
  fi
  echo "bootstrap.sh: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type"
cmake --build "$build_dir" -j"$(nproc)"
