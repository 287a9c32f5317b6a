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
# The cut plane (C), moved by + and - (1/32 of the 2 x 2 x 2 box's diagonal, 0.108) and by a
# shift-drag, then taken away; the title says where it is.
xdotool key --window "$window" c
title_has "C: a cut through the target" "cut +0"
xdotool key --window "$window" plus
title_has "+: the cut goes deeper" "cut +0.108"
xdotool key --window "$window" minus minus
title_has "- twice: nearer the eye" "cut -0.108"
xdotool mousemove --window "$window" 64 40 keydown shift mousedown 1 mousemove --window "$window" 64 104 \
  mouseup 1 keyup shift
title_has "shift-drag half the window down: deeper by half the diagonal" "cut +1.62"
xdotool key --window "$window" c
for _ in $(seq 100); do case "$(xdotool getwindowname "$window")" in *cut*) sleep 0.1 ;; *) break ;; esac; done
case "$(xdotool getwindowname "$window")" in *cut*) fail "C again: the cut stays in the title" ;; esac
quit_viewer "Esc"
[ "$failures" -eq 0 ]
