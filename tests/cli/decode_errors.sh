#!/usr/bin/env bash
# gesturetrace decode on bad input: ragged rows, non-numbers, NaN, too few columns (3-D and 2-D keypoint
# layouts), a bad library (unknown finger, state, pointing, label) and bad --aspect, --up, --min-margin,
# --settle each give one line naming the file and line (or field) and exit code 2, and leave no output.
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
row2d() { local s="0" i; for ((i = 0; i < 42; i++)); do s+=",$i"; done; echo "$s"; }
printf '%s\n%s\n' "$(row2d)" "$(row2d | sed 's/,41$/,x/')" > "$dir/word2d.csv"
printf '%s\n%s,5\n' "$(row2d)" "$(row2d)" > "$dir/ragged2d.csv"
echo '{"gestures": [{"name": "x", "tolerance_deg": 10, "essential": {"index": {"state": "bent"}}}]}' > "$dir/state.json"
echo '{"gestures": [{"name": "x", "tolerance_deg": 10, "essential": {"thumb": {"state": "out", "pointing": "left"}}}]}' > "$dir/pointing.json"
echo '{"gestures": [{"name": "x", "label": "unknown", "tolerance_deg": 10, "essential": {"index": {"state": "curled"}}}]}' > "$dir/label.json"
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
check "$dir/word2d.csv" "word2d.csv: line 2: column y20: expected a number"
check "$dir/ragged2d.csv" "ragged2d.csv: line 2: expected 43 columns, got 44"
LIB="$dir/state.json" check "$dir/ragged.csv" "state.json: /gestures/0/essential/index/state: unknown state \"bent\""
LIB="$dir/pointing.json" check "$dir/ragged.csv" "pointing.json: /gestures/0/essential/thumb/pointing: expected"
LIB="$dir/label.json" check "$dir/ragged.csv" "label.json: /gestures/0/label:"
check "$dir/ragged.csv" "--up: expected +x" --up sideways
check "$dir/ragged.csv" "--min-margin" --min-margin nan
check "$dir/ragged.csv" "--settle" --settle -1
[[ $fail -eq 0 ]] && echo OK
exit $fail
