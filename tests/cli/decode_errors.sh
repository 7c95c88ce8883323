#!/usr/bin/env bash
# gesturetrace decode on bad input: ragged rows, non-numbers, NaN, too few columns, a bad library and a bad
# --aspect each give one line naming the file and line (or field) and exit code 2, and leave no output.
# Args: $1 gesturetrace binary, $2 source dir, $3 build dir.
set -uo pipefail
bin=$1 src=$2 build=$3
dir=$(mktemp -d "$build/decode_errors.XXXXXX")
trap 'rm -rf "$dir"' EXIT
row() { local base=$1 s="" i; for ((i = 0; i < 63; i++)); do s+="${s:+,}$((base + i))"; done; echo "$s"; }
good=$(row 1)
printf '%s\n%s,9\n' "$good" "$good" > "$dir/ragged.csv"
printf '%s\n%s\n' "$good" "${good%,*},abc" > "$dir/word.csv"
printf '%s\n%s\n' "$good" "${good%,*},nan" > "$dir/nan.csv"
printf '1,2,3\n' > "$dir/short.csv"
echo '{"gestures": [{"name": "x", "tolerance_deg": 10, "essential": {"toe": {"curl_deg": 0}}}]}' > "$dir/lib.json"
fail=0
check() {  # file, expected text in the message, extra args...
  local f=$1 want=$2; shift 2
  local msg rc
  msg=$("$bin" decode "$f" --library "${LIB:-$src/models/decoding.json}" -o "$dir/out.csv" "$@" 2>&1 >/dev/null)
  rc=$?
  if [[ $rc -ne 2 ]]; then echo "$f: exit $rc, want 2"; fail=1; fi
  if [[ $(printf '%s\n' "$msg" | wc -l) -ne 1 ]]; then echo "$f: want one line, got: $msg"; fail=1; fi
  if [[ $msg != *"$want"* ]]; then echo "$f: message '$msg' lacks '$want'"; fail=1; fi
  if ls "$dir" | grep -q 'out.csv'; then echo "$f: output left behind"; fail=1; fi
}
check "$dir/ragged.csv" "ragged.csv: line 2: expected 63 columns, got 64"
check "$dir/word.csv" "word.csv: line 2: column z20: expected a number"
check "$dir/nan.csv" "nan.csv: line 2: column z20: expected a finite number"
check "$dir/short.csv" "short.csv: line 1: too few columns"
LIB="$dir/lib.json" check "$dir/ragged.csv" "lib.json: /gestures/0/essential/toe: unknown finger"
check "$dir/ragged.csv" "--aspect" --aspect 16/0
[[ $fail -eq 0 ]] && echo OK
exit $fail
