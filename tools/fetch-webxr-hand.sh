#!/usr/bin/env bash
# Fetch the WebXR generic hand (npm package @webxr-input-profiles/assets, MIT; skinned-hands.md section 1)
# into a cache outside the repository and print the path of dist/profiles/generic-hand/<side>.glb.
# The asset is never committed. Exit 77 (ctest skip) with a reason when node/npm or the registry are
# unavailable, 3 instead when GT_REQUIRE_WEBXR_HAND=1.
#   ${GT_NODE_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/gesturetrace/node}
# Usage: tools/fetch-webxr-hand.sh [right|left]
set -euo pipefail
side=${1:-right}
ASSETS_VERSION=1.0.20
skip() {
  if [ "${GT_REQUIRE_WEBXR_HAND:-0}" = 1 ]; then echo "FAIL: the WebXR generic hand is required but unavailable: $*" >&2; exit 3; fi
  echo "SKIP: $*" >&2
  exit 77
}
command -v npm >/dev/null 2>&1 || skip "npm is not installed (apt-get install npm) to fetch @webxr-input-profiles/assets"
cache="${GT_NODE_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/gesturetrace/node}"
mkdir -p "$cache"
exec 9>"$cache/.webxr-hand.lock"
flock -w 600 9 || skip "timed out waiting for another fetch of @webxr-input-profiles/assets"
glb="$cache/node_modules/@webxr-input-profiles/assets/dist/profiles/generic-hand/$side.glb"
if [ ! -f "$glb" ]; then
  log=$(mktemp)
  if ! npm install --prefix "$cache" --no-audit --no-fund --no-save "@webxr-input-profiles/assets@$ASSETS_VERSION" >"$log" 2>&1; then
    cat "$log" >&2
    code=$(sed -n 's/^npm \(ERR!\|error\) code \(.*\)$/\2/p' "$log" | head -1)
    rm -f "$log"
    skip "npm could not install @webxr-input-profiles/assets@$ASSETS_VERSION (npm error ${code:-unknown}; registry $(npm config get registry 2>/dev/null))"
  fi
  rm -f "$log"
fi
[ -f "$glb" ] || skip "the package has no dist/profiles/generic-hand/$side.glb"
echo "$glb"
