#!/usr/bin/env bash
# strata view end to end under Xvfb (docs/viewer.md): its screenshots against `strata render` of the
# same scene, camera and size, the stereo layouts by position, and the error without a display.
# Screenshots are compared as 8-bit PNGs: at most 2/255 per channel (the two paths round the same
# sRGB curve; measured difference 0). Xvfb is required: a missing xvfb-run fails, it does not skip.
# Usage: viewer_tests.sh path/to/strata path/to/png_diff
set -uo pipefail
strata="$1"
png_diff="$2"
source "$(dirname "$0")/check_helpers.sh"

# xvfb-run -a starts looking for a free display at :99, and two runs at once (two checkouts' suites on
# one machine) can both take it; starting at a random number makes that unlikely.
xvfb() { xvfb-run -a -n "$((100 + RANDOM % 9000))" "$@"; }
view() { xvfb "$strata" view --quiet "$@"; }

expect_error() {  # expect_error NAME CODE PATTERN COMMAND...: exits CODE with a one-line error
  expect_command_error "$@"
}

# Without a display: one line that says how to run headless, exit 2.
expect_error "no display" 2 "no display.*xvfb-run -a strata view" \
  env -u DISPLAY -u WAYLAND_DISPLAY "$strata" view --frames 1
expect_error "--screenshot must be a PNG" 2 "use a .png name" "$strata" view --frames 1 --screenshot "$work/x.exr"
expect_error "a stereo mode the viewer lacks is bad input" 2 "stereo" "$strata" view --frames 1 --stereo top-bottom
expect_error "--record into a folder is bad input" 2 "--record .*: " "$strata" view --frames 1 --record "$work"

if ! command -v xvfb-run >/dev/null; then
  echo "FAIL: xvfb-run is not installed (Debian: xvfb; scripts/setup.sh installs it)"
  exit 1
fi

# Mono: the screenshot is the render, on one device and on three with bricks split between them.
check "render mono" "$strata" render --width 96 --height 80 --quiet --out "$work/render.png"
check "view mono" view --frames 2 --width 96 --height 80 --screenshot "$work/view.png"
check "view mono equals render" "$png_diff" "$work/view.png" "$work/render.png" --max-diff 2
check "view on 3 devices" view --frames 2 --width 96 --height 80 --devices 3 --bricks-per-device 2 \
  --screenshot "$work/view3.png"
check "view on 3 devices equals render" "$png_diff" "$work/view3.png" "$work/render.png" --max-diff 2

# Cut: --crop and --clip are render's, and the screenshot is the clipped render.
cut=(--crop=-0.8,-1,-1,1,0.6,1 --clip=1,0.3,0,-0.2)
check "render cut" "$strata" render --width 96 --height 80 --quiet "${cut[@]}" --out "$work/render_cut.png"
check "view cut" view --frames 2 --width 96 --height 80 "${cut[@]}" --screenshot "$work/view_cut.png"
check "view cut equals render" "$png_diff" "$work/view_cut.png" "$work/render_cut.png" --max-diff 2
check "the cut shows" "$png_diff" "$work/view_cut.png" "$work/render.png" --min-diff 20
expect_error "a bad --clip is bad input" 2 "--clip: expected nx,ny,nz,d" "$strata" view --frames 1 --clip 1,2

# Side by side: each half is that eye of `render --stereo separate` at half the width.
check "render separate eyes" "$strata" render --width 96 --height 96 --quiet --stereo separate --out "$work/eye.png"
check "view side by side" view --frames 2 --width 192 --height 96 --stereo side-by-side --screenshot "$work/sbs.png"
check "left half is the left eye" "$png_diff" "$work/sbs.png" "$work/eye_left.png" --crop-a 0 0 96 96 --max-diff 2
check "right half is the right eye" "$png_diff" "$work/sbs.png" "$work/eye_right.png" --crop-a 96 0 96 96 --max-diff 2
check "the halves differ (parallax)" "$png_diff" "$work/sbs.png" "$work/eye_right.png" --crop-a 0 0 96 96 --min-diff 20

# Anaglyph: the Dubois image of `render --stereo anaglyph`, and not the mono image.
check "render anaglyph" "$strata" render --width 96 --height 80 --quiet --stereo anaglyph --out "$work/ana_r.png"
check "view anaglyph" view --frames 2 --width 96 --height 80 --stereo anaglyph --screenshot "$work/ana_v.png"
check "view anaglyph equals render" "$png_diff" "$work/ana_v.png" "$work/ana_r.png" --max-diff 2
check "anaglyph is not mono" "$png_diff" "$work/ana_v.png" "$work/render.png" --min-diff 20

# Orbiting (the benchmark mode): the camera moved, and the frame rate is printed.
check "view orbiting" bash -c "xvfb-run -a -n $((100 + RANDOM % 9000)) '$strata' view --frames 4 --orbit --width 96 --height 80 \
  --screenshot '$work/orbit.png' | grep -qE 'fps'"
check "the orbit moved the camera" "$png_diff" "$work/orbit.png" "$work/render.png" --min-diff 20

# Playing a time-varying scene: frame i shows step i, so the fourth frame is step 3 of the render.
echo '{"volume": {"generator": "blobs", "dims": [32, 28, 24], "time_steps": 6},
  "transfer_function": {"points": [[0.0, 0, 0, 0, 0], [0.2, 0.2, 0.4, 1.0, 0.0], [1.0, 1.0, 0.9, 0.6, 0.3]]},
  "camera": {"eye": [60, -45, 40], "target": [0, 0, 0], "up": [0, 0, 1], "fov_y_deg": 35},
  "image": {"width": 64, "height": 48}}' >"$work/blobs.json"
check "render the steps" "$strata" render --scene "$work/blobs.json" --frames all --quiet --out "$work/steps/%d.png"
check "view plays" view --scene "$work/blobs.json" --play --frames 4 --screenshot "$work/played.png"
check "the fourth frame shows step 3" "$png_diff" "$work/played.png" "$work/steps/3.png" --max-diff 2
check "which is not step 0" "$png_diff" "$work/played.png" "$work/steps/0.png" --min-diff 20

# Keys and mouse, read off the window title (xdotool drives the window); then each input held past
# its limit, and window resizes against renders at the new sizes.
if command -v xdotool >/dev/null; then
  check "keys: S, [, ], T, drag, Esc" xvfb "$(dirname "$0")/viewer_keys.sh" "$strata"
  check "no key or drag ends the viewer" xvfb "$(dirname "$0")/viewer_limits.sh" "$strata" "$work"
  check "the image follows the window's size" xvfb "$(dirname "$0")/viewer_resize.sh" "$strata" "$png_diff" \
    "$work"
  check "ctrl-drag sets window and level; W resets; O shows the overlay" xvfb \
    "$(dirname "$0")/viewer_window_level.sh" "$strata" "$png_diff" "$work"
  check "K records keyframes for strata render --path" xvfb "$(dirname "$0")/viewer_record.sh" "$strata" \
    "$png_diff" "$work"
else
  failures=$((failures + 1)); echo "FAIL: xdotool is not installed (Debian: xdotool; scripts/setup.sh installs it)"
fi

echo "viewer tests: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
