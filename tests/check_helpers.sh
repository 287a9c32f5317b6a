# Shared by the end-to-end test scripts (sourced): a scratch folder, counters, and two checks.
# The caller sets nothing; it reads $passes and $failures at the end.
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0

check() {  # check NAME COMMAND...: the command must succeed
  local name="$1"; shift
  if "$@" >"$work/out" 2>&1; then passes=$((passes + 1)); else
    failures=$((failures + 1)); echo "FAIL: $name"; cat "$work/out"; fi
}

expect_command_error() {  # NAME CODE PATTERN COMMAND...: exit CODE and a one-line error matching PATTERN
  local name="$1" code="$2" pattern="$3"; shift 3
  "$@" >"$work/out" 2>"$work/err"
  local got=$?
  if [ "$got" -ne "$code" ] || ! grep -qE -e "$pattern" "$work/err" || [ "$(grep -c . "$work/err")" -ne 1 ]; then
    failures=$((failures + 1)); echo "FAIL: $name (exit $got, wanted $code; stderr:)"; cat "$work/err"
  else passes=$((passes + 1)); fi
}
