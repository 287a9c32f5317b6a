#!/usr/bin/env bash
# Device failures injected with STRATA_FAULT, end to end: losing device 0 (the one that holds the
# final image for --blend gpu) works like losing any other, several devices can fail, and malformed
# or out-of-range fault lists are refused as bad input.
# Usage: fault_tests.sh path/to/strata path/to/tests
set -uo pipefail
strata="$1"
source "$2/check_helpers.sh"

expect_error() {  # expect_error NAME CODE PATTERN ARGS...
  local name="$1" code="$2" pattern="$3"; shift 3
  expect_command_error "$name" "$code" "$pattern" "$strata" "$@"
}
small=(--width 32 --height 32 --ert-transmittance 0 --quiet)

check "one device" "$strata" render "${small[@]}" --out "$work/one.exr"
survived() {  # survived NAME FAULT LOST ARGS...: the run survives FAULT, loses LOST devices, equals one device
  local name="$1" fault="$2" lost="$3"; shift 3
  check "$name" env STRATA_FAULT="$fault" "$strata" render "${small[@]}" "$@" --out "$work/$name.exr" \
    --stats "$work/$name.json"
  check "$name: equals one device" "$strata" compare "$work/one.exr" "$work/$name.exr" --tolerance 1e-5
  check "$name: stats count $lost lost" grep -q "\"devices_lost\": $lost" "$work/$name.json"
}
survived LosingDeviceZeroWithGpuBlending device-lost:0 1 --devices 2 --blend gpu
survived LosingDeviceZeroWithCpuBlending device-lost:0 1 --devices 2
survived DeviceZeroOutOfMemoryOnThreeDevices out-of-memory:0 1 --devices 3 --blend gpu
survived LosingTwoOfFourDevices device-lost:0,2 2 --devices 4 --blend gpu --bricks-per-device 2
survived LosingDeviceZeroOverSeveralFrames device-lost:0 1 --devices 3 --blend gpu --frames 3

# Time partition: device 0 renders the first steps; its steps go to another device.
echo '{"volume": {"generator": "blobs", "dims": [16, 16, 16], "time_steps": 4},
  "image": {"width": 24, "height": 24}, "render": {"ert_transmittance": 0}}' >"$work/steps.json"
check "steps on one device" "$strata" render --scene "$work/steps.json" --quiet --frames all --out "$work/s1_%d.exr"
check "LosingDeviceZeroUnderTimePartition" env STRATA_FAULT=device-lost:0 "$strata" render --scene "$work/steps.json" \
  --quiet --frames all --devices 2 --partition time --blend gpu --out "$work/st_%d.exr"
for t in 0 1 2 3; do
  check "LosingDeviceZeroUnderTimePartition: step $t" "$strata" compare "$work/s1_$t.exr" "$work/st_$t.exr" \
    --tolerance 1e-5
done

STRATA_FAULT=device-lost:0,1 expect_error "LosingEveryDeviceFails" 1 'every device failed' render "${small[@]}" \
  --devices 2 --out "$work/none.exr"
check "LosingEveryDeviceWritesNothing" test ! -e "$work/none.exr"
for fault in device-lost:99 device-lost:2 out-of-memory:5,0; do
  STRATA_FAULT=$fault expect_error "FaultOnAMissingDevice: $fault" 2 'STRATA_FAULT: device [0-9]+ does not exist' \
    render "${small[@]}" --devices 2 --out "$work/bad.exr"
done
for fault in device-lost:-1 device-lost: device-lost:0x device-lost:0,,1 'device-lost:0, 1' lost:0 device-lost \
    device-lost:1e0; do
  STRATA_FAULT=$fault expect_error "MalformedFault: $fault" 2 "STRATA_FAULT: expected" render "${small[@]}" \
    --devices 2 --out "$work/bad.exr"
done
STRATA_FAULT=device-lost:1,1 expect_error "FaultListingADeviceTwice" 2 "STRATA_FAULT: lists device 1 twice" \
  render "${small[@]}" --devices 2 --out "$work/bad.exr"
check "BadFaultsWriteNothing" test ! -e "$work/bad.exr"

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
