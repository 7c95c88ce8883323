# Sourced by the cli.*_reproducible tests: a generator program of tools/ regenerates a committed file byte
# for byte, and other parameters give other bytes.

# reproducible_setup BUILD_DIR TOOL OUT_NAME: sets $tool (BUILD_DIR/tools/TOOL) and an empty folder $out.
reproducible_setup() {
  tool="$1/tools/$2"
  out="$1/$3"
  [ -x "$tool" ] || { echo "missing $tool"; exit 1; }
  rm -rf "$out"
  mkdir -p "$out"
}

# expect_committed GENERATED SRC_DIR COMMITTED [TOOL_ARGS...]: GENERATED equals SRC_DIR/COMMITTED byte for
# byte; the failure says how to regenerate the committed file (the tool with TOOL_ARGS and -o COMMITTED).
expect_committed() {
  local generated="$1" src="$2" committed="$3"
  shift 3
  cmp "$generated" "$src/$committed" || {
    echo "FAIL: regenerated $(basename "$committed") differs from $committed (run: $tool${*:+ $*} -o $committed)"
    exit 1
  }
}

# expect_differs A B WHAT: the two files differ (WHAT had an effect).
expect_differs() {
  if cmp -s "$1" "$2"; then
    echo "FAIL: $3 had no effect"
    exit 1
  fi
}
