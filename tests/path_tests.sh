#!/usr/bin/env bash
# strata render --path, end to end at 32 x 32 (docs/scene.md#camera-paths): a 3-frame movie whose first
# and last frames are `strata render` of the keyframes' cameras exactly, whose middle frame is the orbit
# half way round, in mono and stereo; and bad input (the path file, --frames, --out), each one line and
# exit 2 with nothing written.
# Usage: path_tests.sh path/to/strata
set -uo pipefail
strata="$1"
source "$(dirname "$0")/check_helpers.sh"

cat >"$work/k0.json" <<'JSON'
{"volume": {"generator": "marschner-lobb", "dims": [32, 32, 32]}, "spacing": [0.0625, 0.0625, 0.0625],
 "transfer_function": {"points": [[0.0, 0, 0, 0, 0], [0.3, 0.2, 0.4, 1.0, 0.5], [1.0, 1.0, 0.9, 0.6, 4]]},
 "camera": {"eye": [0, -4, 1], "target": [0, 0, 0], "up": [0, 0, 1], "fov_y_deg": 35},
 "image": {"width": 32, "height": 32}, "render": {"step": 0.05}}
JSON
sed 's/"eye": \[0, -4, 1\]/"eye": [4, 0, 1]/' "$work/k0.json" >"$work/k1.json"
# Half way: the orbit 45 degrees round the up axis, at the same distance and elevation, as a drag in the
# viewer turns it (a chord between the eyes would come nearer the target). Measured: equal, bit for bit;
# the tolerance leaves room for rounding in the slerp.
sed 's/"eye": \[0, -4, 1\]/"eye": [2.8284271247461903, -2.8284271247461903, 1]/' "$work/k0.json" >"$work/half.json"
cat >"$work/path.json" <<'JSON'
{"keyframes": [
  {"camera": {"eye": [0, -4, 1], "target": [0, 0, 0], "up": [0, 0, 1], "fov_y_deg": 35}},
  {"camera": {"eye": [4, 0, 1], "target": [0, 0, 0], "up": [0, 0, 1], "fov_y_deg": 35}}
]}
JSON
for k in k0 k1 half; do
  check "render $k" "$strata" render --scene "$work/$k.json" --quiet --out "$work/$k.exr"
done
check "a 3-frame path" "$strata" render --scene "$work/k0.json" --path "$work/path.json" --frames 3 --quiet \
  --out "$work/movie/%04d.exr" --out "$work/movie/%04d.png" --stats "$work/movie_stats.json"
check "stats count the movie's frames" grep -q '"frames": 3' "$work/movie_stats.json"
check "first frame is keyframe 0" "$strata" compare "$work/movie/0000.exr" "$work/k0.exr" --tolerance 0
check "last frame is keyframe 1" "$strata" compare "$work/movie/0002.exr" "$work/k1.exr" --tolerance 0
check "middle frame is the orbit half way" "$strata" compare "$work/movie/0001.exr" "$work/half.exr" --tolerance 1e-5
check "and not a keyframe" "$strata" compare "$work/movie/0001.exr" "$work/k1.exr" --min-difference 0.05
check "the PNGs too" test -s "$work/movie/0002.png"
check "three frames, nothing else" test "$(ls -A "$work/movie" | wc -l)" -eq 6

# Stereo as `strata render` writes it: separate eyes, x_left and x_right of each frame.
check "render keyframe 1's eyes" "$strata" render --scene "$work/k1.json" --quiet --stereo separate \
  --out "$work/k1_eyes.exr"
check "a stereo path" "$strata" render --scene "$work/k0.json" --path "$work/path.json" --frames 3 --quiet \
  --stereo separate --out "$work/eyes/%d.exr"
check "last frame's left eye" "$strata" compare "$work/eyes/2_left.exr" "$work/k1_eyes_left.exr" --tolerance 0
check "last frame's right eye" "$strata" compare "$work/eyes/2_right.exr" "$work/k1_eyes_right.exr" --tolerance 0

# One keyframe is a still.
echo '{"keyframes": [{"camera": {"eye": [4, 0, 1]}}]}' >"$work/still.json"
check "a still" "$strata" render --scene "$work/k0.json" --path "$work/still.json" --frames 2 --quiet \
  --out "$work/still/%d.exr"
check "is the keyframe" "$strata" compare "$work/still/1.exr" "$work/k1.exr" --tolerance 0

# Bad input: one line naming the file or flag, exit 2, and no folder made.
bad() {  # bad NAME PATTERN ARGS...: `render --scene k0.json ARGS --out $work/bad/...` is refused
  local name="$1" pattern="$2"; shift 2
  expect_command_error "$name" 2 "$pattern" "$strata" render --scene "$work/k0.json" "$@"
  if [ -e "$work/bad" ]; then failures=$((failures + 1)); echo "FAIL: $name: wrote $work/bad"; rm -rf "$work/bad"; fi
}
printf '{"keyframes": [' >"$work/broken.json"
echo '{"keyframes": []}' >"$work/empty.json"
echo '{"keyframes": [{"camera": {"eye": [0, -4]}}, {"camera": {}}]}' >"$work/short_eye.json"
echo '{"keyframes": [{"camera": {}}, {"camera": {"eye": [0, -1e+30, 0]}}]}' >"$work/far.json"
echo '{"keyframes": [{"camera": {}, "stereo": {"mode": "anaglyph"}}, {"camera": {}}]}' >"$work/two_modes.json"
echo '{"keyframes": [{"camera": {"projection": "orthographic"}}]}' >"$work/ortho.json"
movie=(--frames 3 --out "$work/bad/%04d.png")
bad "missing path file" "missing.json: cannot open camera path file" --path "$work/missing.json" "${movie[@]}"
bad "bad JSON" "broken.json: invalid JSON" --path "$work/broken.json" "${movie[@]}"
bad "no keyframes" "empty.json: keyframes: no keyframes" --path "$work/empty.json" "${movie[@]}"
bad "a bad camera names its keyframe" "short_eye.json: keyframes\[0\].camera.eye: expected \[x, y, z\]" \
  --path "$work/short_eye.json" "${movie[@]}"
bad "a keyframe beyond the ray caster's range" "far.json: keyframes\[1\].camera.eye: .* is beyond" \
  --path "$work/far.json" --frames 2 --out "$work/bad/%04d.png"
bad "a frame between keyframes too far for the step" "step: 0.05 is too small .* \(at frame 1 of .*far.json\)" \
  --path "$work/far.json" "${movie[@]}"
bad "two stereo modes" "two_modes.json: keyframes: not all in one stereo mode" --path "$work/two_modes.json" \
  "${movie[@]}"
bad "no --frames" "--path: needs --frames N" --path "$work/path.json" --out "$work/bad/%04d.png"
bad "--frames 0" "--frames: expected a count in \[1, 100000\]" --path "$work/path.json" --frames 0 \
  --out "$work/bad/%04d.png"
bad "--frames absurd" "--frames: expected a count" --path "$work/path.json" --frames 1000001 \
  --out "$work/bad/%04d.png"
bad "--frames all" "--frames all: .* with --path" --path "$work/path.json" --frames all --out "$work/bad/%04d.png"
bad "no pattern" "--out .*/bad/movie.png: a path of 3 frames writes one file a frame" --path "$work/path.json" \
  --frames 3 --out "$work/bad/movie.png"
bad "two conversions" "--out .*: a path of 3 frames" --path "$work/path.json" --frames 3 --out "$work/bad/%d%d.png"
bad "a pattern in the folder" "a frame pattern may only be in the file name" --path "$work/path.json" --frames 3 \
  --out "$work/bad/%d/x.png"
bad "stereo with an orthographic path" "--stereo: stereo needs a perspective camera" \
  --path "$work/ortho.json" --frames 1 --stereo anaglyph \
  --out "$work/bad/x.png"
bad "--reference" "--reference: not supported with --path" --path "$work/path.json" "${movie[@]}" --reference

# A failure after frames were rendered (frame 1's name is taken by a folder) leaves no frame of the movie.
mkdir -p "$work/taken/0001.png"
expect_command_error "a frame that cannot be written" 2 "taken/0001.png: " "$strata" render --scene "$work/k0.json" \
  --path "$work/path.json" --frames 3 --out "$work/taken/%04d.png"
check "leaves no frame and no temporary file" test "$(ls -A "$work/taken")" = "0001.png"

echo "path tests: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
