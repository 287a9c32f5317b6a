#!/usr/bin/env bash
# Runs inside xvfb-run (viewer_tests.sh): `strata view --record` with xdotool. K records the scene's own
# camera, a drag and S change the view, K records it side by side; the file then holds both keyframes,
# the first exactly the scene's camera, and `strata render --path` of it starts with the scene's image.
# Usage: viewer_record.sh path/to/strata path/to/png_diff WORK
set -uo pipefail
strata="$1"
png_diff="$2"
work="$3"
source "$(dirname "$0")/viewer_window.sh"
path="$work/recorded.json"

start_viewer --width 64 --height 64 --quiet --record "$path" || exit 1
title_has "first frame" "ms ("
[ -e "$path" ] && fail "the path file exists before the first K"
xdotool key --window "$window" k
title_has "K: one keyframe" "keyframes 1"
xdotool mousemove --window "$window" 32 32 mousedown 1 mousemove --window "$window" 60 40 mouseup 1
xdotool key --window "$window" s k
title_has "S, K: two keyframes" "keyframes 2"
quit_viewer "Esc"

[ "$(grep -c '"camera"' "$path")" -eq 2 ] || fail "two keyframes in the file: $(cat "$path")"
grep -q '"eye":\[2.6,-4.4,2.9\]' <(sed -n 2p "$path") || fail "keyframe 0 is the scene's camera: $(sed -n 2p "$path")"
grep -q '"stereo":{"mode":"side-by-side"}' <(sed -n 3p "$path") ||
  fail "keyframe 1 is side by side: $(sed -n 3p "$path")"
"$strata" render --quiet --width 64 --height 64 --out "$work/scene.png" || fail "render the scene"
"$strata" render --quiet --width 64 --height 64 --path "$path" --frames 2 --stereo mono \
  --out "$work/recorded/%d.png" || fail "render the recorded path"
"$png_diff" "$work/recorded/0.png" "$work/scene.png" --max-diff 0 >/dev/null || fail "frame 0 is the scene's view"
"$png_diff" "$work/recorded/1.png" "$work/scene.png" --min-diff 20 >/dev/null || fail "frame 1 is the dragged view"
[ "$failures" -eq 0 ]
