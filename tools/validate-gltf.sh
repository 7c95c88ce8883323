#!/usr/bin/env bash
# Validate glTF / GLB files with the Khronos glTF-Validator (npm package gltf-validator, JS API
# validateBytes). Prints each file's report summary and its issues; exits 1 if any file has an error
# (with --strict, also on warnings), 77 if node/npm are missing and cannot be installed (ctest skip), or
# 3 instead of 77 when GT_REQUIRE_VALIDATOR=1 (CI where the npm registry is reachable: no silent skip).
# The validator is installed once into a cache folder outside the repository:
#   ${GT_NODE_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/gesturetrace/node}
# Usage: tools/validate-gltf.sh [--strict] FILE.glb...
set -euo pipefail

VALIDATOR_VERSION=2.0.0-dev.3.10
strict=0
files=()
for a in "$@"; do
  case "$a" in
    --strict) strict=1 ;;
    -h|--help) sed -n 2,7p "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) files+=("$a") ;;
  esac
done
if [ ${#files[@]} -eq 0 ]; then
  echo "usage: $0 [--strict] FILE.glb..." >&2
  exit 2
fi
for f in "${files[@]}"; do
  [ -r "$f" ] || { echo "validate-gltf: cannot read $f" >&2; exit 2; }
done

skip() {
  if [ "${GT_REQUIRE_VALIDATOR:-0}" = 1 ]; then
    echo "FAIL: the glTF validator is required (GT_REQUIRE_VALIDATOR=1) but unavailable: $*" >&2
    exit 3
  fi
  echo "SKIP: $*" >&2
  exit 77
}

# node and npm: install from Debian if absent and we are root, else skip.
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "validate-gltf: installing nodejs and npm with apt-get" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends nodejs npm >&2 ||
      { apt-get -o DPkg::Lock::Timeout=600 update >&2 &&
        apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends nodejs npm >&2; } ||
      skip "nodejs/npm are not installed and apt-get could not install them"
  else
    skip "nodejs/npm are not installed (run as root to let this script apt-get them)"
  fi
fi

cache="${GT_NODE_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/gesturetrace/node}"
mkdir -p "$cache"
# Two tests may call this at once on a new machine: one installs, the other waits for it.
exec 8>"$cache/.install.lock"
flock -w 600 8 || skip "timed out waiting for another gltf-validator install"
if [ ! -f "$cache/node_modules/gltf-validator/package.json" ]; then
  echo "validate-gltf: installing gltf-validator@$VALIDATOR_VERSION into $cache" >&2
  npm_log=$(mktemp)
  if ! npm install --prefix "$cache" --no-audit --no-fund --no-save "gltf-validator@$VALIDATOR_VERSION" >"$npm_log" 2>&1; then
    cat "$npm_log" >&2
    # npm's own error code says why: ECONNREFUSED / ENOTFOUND (no registry), SELF_SIGNED_CERT_IN_CHAIN (a
    # TLS-intercepting proxy whose CA this machine does not trust), E404, ...
    code=$(sed -n 's/^npm \(ERR!\|error\) code \(.*\)$/\2/p' "$npm_log" | head -1)
    rm -f "$npm_log"
    skip "npm could not install gltf-validator@$VALIDATOR_VERSION (npm error ${code:-unknown}; registry $(npm config get registry 2>/dev/null))"
  fi
  cat "$npm_log" >&2
  rm -f "$npm_log"
fi
flock -u 8

NODE_PATH="$cache/node_modules" GT_STRICT="$strict" node - "${files[@]}" <<'EOF'
const fs = require('fs');
const path = require('path');
const validator = require('gltf-validator');
const strict = process.env.GT_STRICT === '1';
const names = ['error', 'warning', 'info', 'hint'];
(async () => {
  let failed = false;
  for (const file of process.argv.slice(2)) {
    const bytes = new Uint8Array(fs.readFileSync(file));
    const report = await validator.validateBytes(bytes, {
      uri: path.basename(file),
      maxIssues: 200,
      externalResourceFunction: (uri) => new Promise((resolve, reject) => {
        fs.readFile(path.resolve(path.dirname(file), decodeURIComponent(uri)), (err, data) =>
          err ? reject(err.toString()) : resolve(new Uint8Array(data)));
      }),
    });
    const i = report.issues;
    const info = report.info || {};
    console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos, ${i.numHints} hints` +
                ` (validator ${report.validatorVersion}; ${info.generator || 'no generator'};` +
                ` ${info.totalTriangleCount || 0} triangles, ${info.totalVertexCount || 0} vertices)`);
    // Errors and warnings in full; infos and hints counted per code (tangents without a normal map,
    // empty tip nodes and the like are expected there).
    const counted = {};
    for (const m of i.messages) {
      if (m.severity <= 1) console.log(`  ${names[m.severity]} ${m.code} ${m.pointer || ''}: ${m.message}`);
      else counted[`${names[m.severity]} ${m.code}`] = (counted[`${names[m.severity]} ${m.code}`] || 0) + 1;
    }
    for (const [k, n] of Object.entries(counted)) console.log(`  ${k} x${n}`);
    if (i.numErrors > 0 || (strict && i.numWarnings > 0)) failed = true;
  }
  process.exit(failed ? 1 : 0);
})().catch((e) => { console.error('validate-gltf: ' + e); process.exit(2); });
EOF
