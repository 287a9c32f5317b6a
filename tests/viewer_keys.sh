#!/usr/bin/env bash
# Runs inside xvfb-run (viewer_tests.sh): drives a `strata view` window with xdotool and reads its
# title, which says the stereo mode, the step and the transfer function.
# Usage: viewer_keys.sh path/to/strata
set -uo pipefail
strata="$1"
source "$(dirname "$0")/viewer_window.sh"

start_viewer --width 128 --height 128 || exit 1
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
quit_viewer "Esc"
[ "$failures" -eq 0 ]
