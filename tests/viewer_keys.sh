#!/usr/bin/env bash
# Runs inside xvfb-run (viewer_tests.sh): drives a `strata view` window with xdotool and reads its
# title, which says the stereo mode, the step and the transfer function. Each wait polls up to 60 s.
# Usage: viewer_keys.sh path/to/strata
set -uo pipefail
strata="$1"
"$strata" view --width 128 --height 128 &
pid=$!
failures=0

title_has() {  # title_has NAME TEXT: wait until the window title contains TEXT
  for _ in $(seq 600); do
    case "$(xdotool getwindowname "$window" 2>/dev/null)" in *"$2"*) return 0 ;; esac
    sleep 0.1
  done
  failures=$((failures + 1)); echo "FAIL: $1: title '$(xdotool getwindowname "$window")' lacks '$2'"
}

window=""
for _ in $(seq 600); do
  window=$(xdotool search --name "strata view: " 2>/dev/null | head -1) && [ -n "$window" ] && break
  sleep 0.1
done
if [ -z "$window" ]; then echo "FAIL: no window with a frame time in its title"; kill "$pid"; exit 1; fi
title_has "first frame" "ms ("
title_has "starts mono with the scene's transfer function" "mono, step 0.007812, tf scene"
xdotool mousemove --window "$window" 64 64 mousedown 1 mousemove --window "$window" 90 70 mouseup 1
xdotool key --window "$window" s
title_has "S: side by side" "side-by-side"
xdotool key --window "$window" s
title_has "S again: anaglyph" "anaglyph"
xdotool key --window "$window" bracketright
title_has "]: the step doubles" "step 0.01562"
xdotool key --window "$window" bracketleft bracketleft
title_has "[ twice: the step halves twice" "step 0.003906"
xdotool key --window "$window" t
title_has "T: grey ramp" "tf grey ramp"
xdotool key --window "$window" t
title_has "T again: high contrast" "tf high contrast"
xdotool key --window "$window" Escape
for _ in $(seq 600); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
if kill -0 "$pid" 2>/dev/null; then failures=$((failures + 1)); echo "FAIL: Esc did not quit"; kill "$pid"; fi
wait "$pid"
code=$?
[ "$code" -eq 0 ] || { failures=$((failures + 1)); echo "FAIL: exit $code after Esc (3: validation messages)"; }
[ "$failures" -eq 0 ]
