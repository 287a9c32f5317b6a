#!/usr/bin/env bash
# Runs inside xvfb-run (viewer_tests.sh): no key or drag ends `strata view`. Each input that changes a
# setting is held far past its end with xdotool repeats: the step keys stop at the smallest step the
# renderer accepts for the view (the title says so) and at the largest, the wheel stops short of the
# target and of where no step could see the volume, orbits stop short of the poles, pans stay near
# the volume; stereo and an orthographic camera included. Each viewer then quits with exit 0.
# Usage: viewer_limits.sh path/to/strata SCRATCH_FOLDER
set -uo pipefail
strata="$1"
work="$2"
source "$(dirname "$0")/viewer_window.sh"

wheel() {  # wheel BUTTON COUNT: 4 turns towards the target, 5 away
  xdotool mousemove --window "$window" 16 16 click --repeat "$2" --delay 5 "$1"
}
drags() {  # drags BUTTON X0 Y0 X1 Y1 COUNT: COUNT drags from (X0, Y0) to (X1, Y1), window pixels
  for _ in $(seq "$6"); do
    xdotool mousemove --window "$window" "$2" "$3" mousedown "$1" mousemove --window "$window" "$4" "$5" mouseup "$1"
  done
}
sync_on_step() {  # sync_on_step NAME KEY STEP: after KEY the title shows STEP, so every earlier input was drawn
  xdotool key --window "$window" "$2"
  title_has "$1" "step $3"
}

# The step keys, on a dense box: every ray ends within a few dozen samples of entering it, so that
# frames at the smallest step (the ray caster's most samples a ray) stay quick. Mono and side by side.
box_scene() {  # box_scene CAMERA_JSON
  echo '{"volume": {"generator": "constant", "dims": [8, 8, 8], "value": 1},
    "transfer_function": {"points": [[0, 0, 0, 0, 0], [1, 1, 0.8, 0.5, 2000]]},
    "camera": '"$1"', "image": {"width": 32, "height": 32}, "render": {"step": 0.25}}'
}

step_keys() {
  box_scene '{"eye": [0, -40, 10], "target": [0, 0, 0]}' >"$work/box.json"
  start_viewer --scene "$work/box.json" || return
  xdotool key --window "$window" --repeat 40 --delay 20 bracketleft
  title_has "[ held forty times: the step stops at the smallest this view allows" "(smallest for this view)" || return
  xdotool key --window "$window" s
  title_has "S at the smallest step: side by side" "side-by-side" || return
  title_has "side by side at the smallest step: each eye's own limit" "(smallest for this view)" || return
  xdotool key --window "$window" s s
  title_has "S twice more: mono again" "mono" || return
  xdotool key --window "$window" --repeat 40 --delay 20 bracketright
  title_has "] held forty times: the step stops at the largest" "(largest)" || return
  sync_on_step "[ once from the largest: the step halves" bracketleft "6.928" || return
  quit_viewer "the step keys held"
}

# The camera, on the default scene at its default step: the wheel far out (about 100 steps out used
# to end the viewer: the step became too small for the rays' reach), far in, orbits past both poles
# and long pans.
camera_moves() {
  start_viewer --width 48 --height 48 || return
  wheel 5 150
  sync_on_step "wheel out 150 steps" bracketright "0.01562" || return
  wheel 4 400
  sync_on_step "wheel in 400 steps" bracketleft "0.007812" || return
  drags 1 24 4 24 44 12
  drags 1 24 44 24 4 24
  sync_on_step "orbits past both poles" bracketright "0.01562" || return
  drags 3 4 24 44 24 20
  drags 2 24 4 24 44 20
  wheel 5 150
  drags 3 44 44 4 4 20
  sync_on_step "pans, near and far" bracketleft "0.007812" || return
  quit_viewer "the camera held at its limits"
}

# An orthographic camera: the wheel changes its height, which spreads the rays' origins.
orthographic() {
  box_scene '{"projection": "orthographic", "eye": [0, -40, 10], "target": [0, 0, 0], "height": 20}' >"$work/ortho.json"
  start_viewer --scene "$work/ortho.json" || return
  wheel 5 150
  sync_on_step "orthographic: wheel out 150 steps" bracketright "0.5" || return
  wheel 4 400
  sync_on_step "orthographic: wheel in 400 steps" bracketleft "0.25" || return
  xdotool key --window "$window" --repeat 40 --delay 20 bracketleft
  title_has "orthographic: [ held forty times" "(smallest for this view)" || return
  quit_viewer "the orthographic camera held at its limits"
}

step_keys
camera_moves
orthographic
[ "$failures" -eq 0 ]
