#!/usr/bin/env bash
# Runs inside xvfb-run (viewer_tests.sh): `strata view` follows its window's size. The window is
# resized with xdotool; once the title says the new size, Esc quits and the screenshot (the image
# shown last) must be `strata render` of the same view at that size, within 2/255 per channel. X
# drivers (lavapipe's) need not report a resize as out of date, so the viewer has to notice it.
# Usage: viewer_resize.sh path/to/strata path/to/png_diff SCRATCH_FOLDER
set -uo pipefail
strata="$1"
png_diff="$2"
work="$3"
source "$(dirname "$0")/viewer_window.sh"

compare() {  # compare NAME PNG_DIFF_ARGS...
  "$png_diff" "${@:2}" --max-diff 2 >"$work/diff" 2>&1 || { fail "$1"; cat "$work/diff"; }
}

# resized NAME each|last VIEW_FLAGS -- WxH...: start at 96 x 96, resize through the sizes (waiting for
# a frame at each size, or only at the last), quit, and keep the image shown last in NAME.png.
resized() {
  local name="$1" wait="$2" flags=() size
  shift 2
  while [ "$1" != "--" ]; do flags+=("$1"); shift; done
  shift
  start_viewer --quiet --width 96 --height 96 "${flags[@]}" --screenshot "$work/$name.png" || return
  for size in "$@"; do
    xdotool windowsize "$window" "${size%x*}" "${size#*x}"
    [ "$wait" = last ] || title_has "$name: the window became $size" "strata view: $size," || return
  done
  [ "$wait" = each ] || title_has "$name: the window became $size at last" "strata view: $size," || return
  quit_viewer "$name"
}

for size in 50x30 128x128 112x72; do
  "$strata" render --width "${size%x*}" --height "${size#*x}" --quiet --out "$work/render_$size.png" ||
    fail "render at $size"
done
"$strata" render --width 56 --height 72 --quiet --stereo separate --out "$work/eye.png" || fail "render the eyes"

resized shrunk each -- 50x30
compare "shrunk to 50x30: the screenshot is the render at 50x30" "$work/shrunk.png" "$work/render_50x30.png"
resized grown each -- 128x128
compare "grown to 128x128: the screenshot is the render at 128x128" "$work/grown.png" "$work/render_128x128.png"
resized shrunk_and_grown each -- 50x30 112x72
compare "shrunk to 50x30, then grown to 112x72" "$work/shrunk_and_grown.png" "$work/render_112x72.png"
# A storm of resizes, down to 1 x 1 and up, without waiting for frames between them; then 50 x 30.
resized storm last -- 1x1 200x40 7x90 1x1 160x160 3x3 128x8 64x64 50x30
compare "after a storm of resizes: the render at 50x30" "$work/storm.png" "$work/render_50x30.png"
# Side by side: each eye is half the new width.
resized side_by_side each --stereo side-by-side -- 50x30 112x72
compare "side by side at 112x72: the left half is the left eye at 56x72" "$work/side_by_side.png" \
  "$work/eye_left.png" --crop-a 0 0 56 72
compare "side by side at 112x72: the right half is the right eye" "$work/side_by_side.png" \
  "$work/eye_right.png" --crop-a 56 0 56 72
[ "$failures" -eq 0 ]
