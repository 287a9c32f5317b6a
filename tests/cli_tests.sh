#!/usr/bin/env bash
# End-to-end checks of the strata command: outputs, stats, and what bad input gets.
# Usage: cli_tests.sh path/to/strata path/to/tests
set -uo pipefail
strata="$1"
here="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0

check() {  # check NAME COMMAND...: the command must succeed
  local name="$1"; shift
  if "$@" >"$work/out" 2>&1; then passes=$((passes + 1)); else
    failures=$((failures + 1)); echo "FAIL: $name"; cat "$work/out"; fi
}

expect_error() {  # expect_error NAME CODE PATTERN ARGS...: exit CODE, a one-line error matching PATTERN
  local name="$1" code="$2" pattern="$3"; shift 3
  "$strata" "$@" >"$work/out" 2>"$work/err"
  local got=$?
  if [ "$got" -ne "$code" ] || ! grep -qE "$pattern" "$work/err" || [ "$(grep -c . "$work/err")" -ne 1 ]; then
    failures=$((failures + 1)); echo "FAIL: $name (exit $got, wanted $code; stderr:)"; cat "$work/err"
  else passes=$((passes + 1)); fi
}

# A small render with both outputs and stats.
check "render writes exr, png and stats" "$strata" render --width 64 --height 48 --frames 2 --quiet \
  --out "$work/a.exr" --out "$work/a.png" --stats "$work/a.json"
check "exr exists" test -s "$work/a.exr"
check "png exists" test -s "$work/a.png"
for key in frame_ms frame_ms_min frame_ms_max samples_per_second samples devices width height step; do
  check "stats has $key" grep -q "\"$key\"" "$work/a.json"
done
check "stats width is 64" grep -qE '"width": 64' "$work/a.json"
check "--quiet prints nothing" bash -c "[ -z \"\$('$strata' render --width 16 --height 16 --quiet 2>&1)\" ]"
check "reference renders" "$strata" render --reference --width 32 --height 32 --quiet --out "$work/r.exr"
check "info lists a device" bash -c "'$strata' info | grep -q 'queue family'"

# Bad input: one line, exit 2, nothing written.
echo '{"volume": {"generator": "constant", "dims": [4, 4, 4]}, "render": {"step": -1}}' >"$work/neg.json"
expect_error "negative step" 2 'render.step' render --scene "$work/neg.json" --out "$work/neg.png"
check "no image after an error" test ! -e "$work/neg.png"
echo '{"volume": {"generator": "constant", "dims": [4, 4, 4]}, "camera": {"fovy": 30}}' >"$work/unknown.json"
expect_error "unknown key" 2 'camera.fovy' render --scene "$work/unknown.json"
echo '{"volume": ' >"$work/broken.json"
expect_error "broken JSON" 2 'broken.json' render --scene "$work/broken.json"
echo '{"volume": {"file": "missing.raw", "dims": [4, 4, 4], "type": "uint8"}}' >"$work/missing.json"
expect_error "missing volume file" 2 'missing.raw' render --scene "$work/missing.json"
head -c 10 /dev/zero >"$work/short.raw"
echo '{"volume": {"file": "short.raw", "dims": [4, 4, 4], "type": "uint8"}}' >"$work/short.json"
expect_error "truncated raw file" 2 'short.raw' render --scene "$work/short.json"
expect_error "unknown flag" 2 'bogus' render --bogus
expect_error "unknown output format" 2 'jpg' render --out "$work/x.jpg"

echo "cli: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
