#!/usr/bin/env bash
# Strata on lavapipe as if the GPU had a copy engine (docs/copy-engine.md): the queue-family shim presents
# a transfer-only family under the validation layer. Checks the layer order the loader built, that
# uploads take the transfer-only family, that images equal those without the shim (static scenes on 1
# and 3 devices, every time-varying residency and partition), that validation stays silent, and that a
# release barrier dropped on purpose (the fault layer, above validation) is caught.
# Usage: copy_engine_tests.sh path/to/strata path/to/build
set -uo pipefail
strata="$1"
build="$2"
source "$(dirname "$0")/check_helpers.sh"
here="$(cd "$(dirname "$0")" && pwd)"
export STRATA_VALIDATION=1
# The renders "without the shim" must be without it even when this runs inside the shim's environment.
unset STRATA_LAYERS_BELOW_VALIDATION VK_INSTANCE_LAYERS STRATA_DROP_RELEASE

cat >"$work/blobs.json" <<'JSON'
{"volume": {"generator": "blobs", "dims": [32, 28, 24], "time_steps": 5},
 "transfer_function": {"points": [[0.0, 0, 0, 0, 0], [0.2, 0.2, 0.4, 1.0, 0.0], [1.0, 1.0, 0.9, 0.6, 0.3]]},
 "camera": {"eye": [60, -45, 40], "target": [0, 0, 0], "up": [0, 0, 1], "fov_y_deg": 35},
 "image": {"width": 32, "height": 24}, "render": {"step": 0.5, "ert_transmittance": 0}}
JSON

shim() { (source "$here/copy_engine_env.sh" "$build" && "$@"); }
broken() { (export STRATA_DROP_RELEASE=1 && source "$here/copy_engine_env.sh" "$build" && "$@"); }

# The loader's own account of each call stack (instance and device), top first: validation must come
# before the shim, which must be the last layer above the driver.
stack_order() {  # prints the layers of every "layer callstack" block, one block a line
  VK_LOADER_DEBUG=layer "$@" render --scene "$work/blobs.json" --quiet --out "$work/stack.exr" 2>&1 |
    awk '/layer callstack setup to/ {if (s) print s; s=""; on=1; next}
         on && /<Drivers>|<Device>/ {print s; s=""; on=0} on && $2 ~ /^VK_LAYER_/ {s = s $2 " "}'
}
shim stack_order "$strata" >"$work/stacks"
check "the loader built an instance and a device chain" test "$(grep -c . "$work/stacks")" -ge 2
check "every chain: validation, then the shim, then the driver" \
  bash -c '! grep -vE "VK_LAYER_KHRONOS_validation VK_LAYER_STRATA_queue_family_shim $" "$1"' _ "$work/stacks"
broken stack_order "$strata" >"$work/broken_stacks"
check "the fault layer sits above validation" \
  bash -c '! grep -vE "VK_LAYER_STRATA_drop_release VK_LAYER_KHRONOS_validation VK_LAYER_STRATA_queue_family_shim $" "$1"' \
  _ "$work/broken_stacks"

shim "$strata" info >"$work/info" 2>&1
check "info under the shim is validation-clean" shim "$strata" info
check "info lists the transfer-only family" grep -q "queue family 1: 1 x transfer$" "$work/info"
check "uploads take the copy engine" grep -q "uploads on copy engine (transfer-only family) (family 1, queue 0)" "$work/info"
"$strata" info >"$work/plain_info" 2>&1
check "without the shim, lavapipe has one family" bash -c '! grep -q "queue family 1" "$1"' _ "$work/plain_info"

# Static scenes: the same image with and without the shim, on 1 and 3 devices.
both() {  # both NAME ARGS...: render ARGS into plain/NAME.exr and shim/NAME.exr and compare them
  local name="$1"; shift
  mkdir -p "$work/plain" "$work/shim"
  check "$name" "$strata" render --quiet --out "$work/plain/$name.exr" "$@"
  check "$name under the shim" shim "$strata" render --quiet --out "$work/shim/$name.exr" "$@"
  check "$name equals itself under the shim" "$strata" compare "$work/plain/$name.exr" "$work/shim/$name.exr" --tolerance 0
}
for scene in sphere marschner-lobb tf-bands; do
  for devices in 1 3; do
    both "$scene-$devices" --scene "$here/../scenes/$scene.json" --width 96 --height 80 --devices "$devices"
  done
done

# Time-varying volumes: every residency mode, time partition and bricks; uploads stream through the
# transfer queue while frames render.
play() {  # play NAME ARGS...: all frames, with and without the shim, equal frame by frame
  local name="$1"; shift
  check "blobs $name" "$strata" render --scene "$work/blobs.json" --frames all --quiet --out "$work/plain/$name-%02d.exr" "$@"
  check "blobs $name under the shim" shim "$strata" render --scene "$work/blobs.json" --frames all --quiet \
    --out "$work/shim/$name-%02d.exr" --stats "$work/$name.json" "$@"
  check "blobs $name: stats name the copy engine" grep -q "copy engine" "$work/$name.json"
  for t in 00 01 02 03 04; do
    check "blobs $name, step $t, equals itself under the shim" \
      "$strata" compare "$work/plain/$name-$t.exr" "$work/shim/$name-$t.exr" --tolerance 0
  done
}
play cache --residency cache
play stream --residency stream
play async --residency async --prefetch 2
play time --partition time --devices 3 --residency async --prefetch 1
play bricks --devices 3 --bricks-per-device 2 --residency async

# Test the test: with the transfer family's release barriers dropped (above validation, so validation
# sees Strata's commands without them), validation must report the unmatched acquire.
broken "$strata" render --scene "$work/blobs.json" --frames all --quiet --out "$work/broken-%02d.exr" \
  --residency async >"$work/out" 2>"$work/broken_err"
broken_status=$?
check "a dropped release fails the render" test "$broken_status" -ne 0
check "validation reports messages for it" grep -qE "the validation layer reported [1-9][0-9]* message" "$work/broken_err"
# The release's layout change, left in place without its families, already made the image
# SHADER_READ_ONLY on the transfer queue: the acquire that follows names TRANSFER_DST as its old layout.
check "validation names the image's layout" grep -q "UNASSIGNED-CoreValidation-DrawState-InvalidImageLayout" \
  "$work/broken_err"

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
