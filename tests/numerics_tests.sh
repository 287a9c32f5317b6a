#!/usr/bin/env bash
# End-to-end checks of the numbers a scene hands the renderer: values a float cannot hold are refused
# with the scene file, the key and the value, and nothing is written; what is accepted renders finite.
# Usage: numerics_tests.sh path/to/strata
set -uo pipefail
strata="$1"
source "$(dirname "$0")/check_helpers.sh"

sphere_scene() {  # sphere_scene FILE POINTS: the issue's 16^3 sphere with a transfer function
  echo "{\"volume\": {\"generator\": \"sphere\", \"dims\": [16, 16, 16], \"radius\": 6},
         \"transfer_function\": {\"points\": $2}, \"camera\": {\"eye\": [0, -40, 10]},
         \"image\": {\"width\": 32, \"height\": 32}}" >"$1"
}

refused() {  # refused NAME PATTERN POINTS: exit 2, one line naming the scene and the key, no image
  local name="$1" pattern="$2" points="$3"
  sphere_scene "$work/scene.json" "$points"
  rm -f "$work/out.png" "$work/out.exr"
  expect_command_error "$name" 2 "$pattern" "$strata" render --scene "$work/scene.json" --quiet \
    --out "$work/out.png" --out "$work/out.exr"
  check "$name: nothing written" test ! -e "$work/out.png" -a ! -e "$work/out.exr"
  expect_command_error "$name (reference)" 2 "$pattern" "$strata" render --reference --scene "$work/scene.json" \
    --quiet --out "$work/out.exr"
}

# Regression: sigma 1e100 passed parsing (finite as a double), and the GPU image was NaN, written as a
# transparent PNG with exit 0.
refused "sigma 1e100" 'scene.json: transfer_function.points\[1\]: sigma 1e\+100 exceeds 3.40282e\+38' \
  '[[0, 0, 0, 0, 0], [1, 1, 1, 1, 1e100]]'
refused "sigma just above the largest float" 'points\[0\]: sigma 3.41e\+38 exceeds 3.40282e\+38' \
  '[[0, 0, 0, 0, 3.41e38], [1, 1, 1, 1, 1]]'
refused "colour 1e308" 'scene.json: transfer_function.points\[1\]: colour 1e\+308 exceeds 1e\+30' \
  '[[0, 0, 0, 0, 0], [1, 1e308, 1, 1, 1]]'
refused "colour 2e30" 'points\[0\]: colour 2e\+30 exceeds 1e\+30' '[[0, 0, 0, 2e30, 1]]'

# The largest accepted values render, on the GPU and in the reference, to finite images (a NaN one
# would not be written: exit 1).
sphere_scene "$work/max.json" '[[0, 0, 0, 0, 0], [1, 1e30, 1e30, 1e30, 3.4028234e38]]'
for flags in "" "--reference" "--devices 3" "--preintegration on" "--shading on" "--step 4 --ert-transmittance 0"; do
  # shellcheck disable=SC2086
  check "largest values render: $flags" "$strata" render --scene "$work/max.json" --quiet $flags --out "$work/max.exr"
  check "largest values: finite ($flags)" "$strata" compare "$work/max.exr" "$work/max.exr" --tolerance 0
done

# A float volume's value range is mapped in float on the GPU: one too narrow (or too wide) for a float's
# scale gave x * inf - inf = NaN in every sample. Refused, naming the volume file.
head -c 256 /dev/zero >"$work/zeros.raw"
for range in "[0, 1e-300]" "[-1e300, 1e300]" "[0, 1e38]"; do
  echo "{\"volume\": {\"file\": \"zeros.raw\", \"dims\": [4, 4, 4], \"type\": \"float32\", \"range\": $range},
         \"transfer_function\": {\"points\": [[0, 1, 1, 1, 5], [1, 1, 1, 1, 5]]}, \"lighting\": {},
         \"image\": {\"width\": 16, \"height\": 16}}" >"$work/range.json"
  for flags in "" "--reference"; do
    # shellcheck disable=SC2086
    expect_command_error "float range $range $flags" 2 'zeros.raw: value range .* cannot be mapped to \[0, 1\] in float' \
      "$strata" render --scene "$work/range.json" --quiet $flags --out "$work/range.exr"
  done
done
check "a float range refused: nothing written" test ! -e "$work/range.exr"

echo "numerics_tests: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
