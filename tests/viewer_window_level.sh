#!/usr/bin/env bash
# Runs inside xvfb-run (viewer_tests.sh): window and level set with ctrl + left drag, W and O, checked
# by the title and the screenshot taken at quit. A drag a quarter of the window left halves the
# window's width (W 0.5), and one an eighth down lowers the level by an eighth of it (L 0.4375): the
# picture is then `strata render` with the transfer function's points moved from v to 0.1875 + v / 2
# (window_level.hpp), written out below. The overlay toggled on and off again leaves the pixels of a
# viewer without one, and shown it changes them; it survives resizes.
# Usage: viewer_window_level.sh path/to/strata path/to/png_diff WORK_DIR
set -uo pipefail
strata="$1"
png_diff="$2"
work="$3"
source "$(dirname "$0")/viewer_window.sh"

same() {  # same NAME A B [png_diff flags]
  "$png_diff" "$2" "$3" "${@:4}" || fail "$1"
}

refined() {  # refined NAME: wait until the frame after the drag is drawn at full resolution
  title_has "$1" "$2"
  for _ in $(seq 600); do
    case "$(xdotool getwindowname "$window" 2>/dev/null)" in *moving*) sleep 0.1 ;; *) return 0 ;; esac
  done
  fail "$1: still moving"
}

ctrl_drag() {  # ctrl_drag X0 Y0 X1 Y1
  xdotool mousemove --window "$window" "$1" "$2" keydown ctrl mousedown 1 mousemove --window "$window" "$3" "$4" \
    mouseup 1 keyup ctrl
}

sed -e 's/"points": \[/"points": [[0.0, 0.00, 0.00, 0.00, 0.0],/' \
    -e 's/\[0.00, 0.00, 0.00, 0.00, 0.0\],/[0.1875, 0.00, 0.00, 0.00, 0.0],/' \
    -e 's/\[0.25,/[0.3125,/; s/\[0.35,/[0.3625,/; s/\[0.42,/[0.3975,/; s/\[0.50,/[0.4375,/' \
    -e 's/\[0.58,/[0.4775,/; s/\[0.66,/[0.5175,/; s/\[0.75,/[0.5625,/' \
    -e 's/\[1.00, 1.00, 0.95, 0.85, 40.0\]/[0.6875, 1.00, 0.95, 0.85, 40.0], [1.0, 1.00, 0.95, 0.85, 40.0]/' \
    "$(dirname "$0")/../scenes/default.json" >"$work/windowed.json"
"$strata" render --width 96 --height 96 --quiet --out "$work/wl_base.png" || fail "render"
"$strata" render --scene "$work/windowed.json" --width 96 --height 96 --quiet --out "$work/wl_windowed.png" ||
  fail "render windowed"

start_viewer --quiet --width 96 --height 96 --screenshot "$work/wl_drag.png" || exit 1
title_has "the scene's window" "tf scene, W 1 L 0.5"
ctrl_drag 60 60 36 60
title_has "ctrl-drag left a quarter: the window halves" "W 0.5 L 0.5"
ctrl_drag 60 40 60 52
refined "ctrl-drag down an eighth: the level goes down an eighth of the window" "W 0.5 L 0.4375"
quit_viewer "Esc after the drag"
same "the dragged window is render's with the windowed function" "$work/wl_drag.png" "$work/wl_windowed.png" --max-diff 2
same "the window changed the picture" "$work/wl_drag.png" "$work/wl_base.png" --min-diff 20

start_viewer --quiet --width 96 --height 96 --screenshot "$work/wl_reset.png" || exit 1
title_has "first frame" "W 1 L 0.5"
ctrl_drag 60 60 30 80
for _ in $(seq 600); do
  case "$(xdotool getwindowname "$window" 2>/dev/null)" in *"W 1 L 0.5"*) sleep 0.1 ;; *) break ;; esac
done
case "$(xdotool getwindowname "$window")" in *"W 1 L 0.5"*) fail "a drag moves the window" ;; esac
xdotool key --window "$window" w
refined "W: the scene's window again" "W 1 L 0.5"
xdotool key --window "$window" o o
quit_viewer "Esc after W, O, O"
same "W and O twice give the viewer's own pixels" "$work/wl_reset.png" "$work/wl_base.png"

overlay=on start_viewer --quiet --width 96 --height 96 --screenshot "$work/wl_overlay.png" || exit 1
title_has "overlay shown" "W 1 L 0.5"
quit_viewer "Esc with the overlay"
same "the overlay shows" "$work/wl_overlay.png" "$work/wl_base.png" --min-diff 20

overlay=on start_viewer --quiet --width 96 --height 96 --screenshot "$work/wl_hidden.png" || exit 1
title_has "overlay shown" "W 1 L 0.5"
xdotool key --window "$window" o
quit_viewer "Esc after O"
same "O hides it: the viewer's own pixels" "$work/wl_hidden.png" "$work/wl_base.png"

# The overlay's framebuffers follow the swapchain through resizes (validation stays silent: exit 0).
overlay=on start_viewer --quiet --width 96 --height 80 || exit 1
title_has "overlay shown" "96x80"
xdotool windowsize "$window" 160 120
title_has "grown with the overlay" "160x120"
xdotool windowsize "$window" 50 30
title_has "shrunk with the overlay" "50x30"
quit_viewer "Esc after resizes with the overlay"
[ "$failures" -eq 0 ]
