#!/usr/bin/env bash
# Each real dataset's scene renders on 4 logical devices as on one (early termination off, so the
# bricks' own termination cannot differ). Measured max abs differences: MRI 6.3e-6, ocean 8.1e-6, CT head
# 5.6e-5 (its bone threshold is a near-step in the transfer function, where float rounding of the
# texture coordinate in a brick moves sigma most); the tolerance is 1e-4.
# Usage: real_data_devices.sh strata scenes_dir
set -uo pipefail
strata="$1"
scenes="$2"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
for scene in ct-head mri-brain ocean-temperature; do
  args=(render --scene "$scenes/$scene.json" --width 96 --height 96 --ert-transmittance 0 --quiet)
  if "$strata" "${args[@]}" --out "$work/one.exr" && "$strata" "${args[@]}" --devices 4 --out "$work/four.exr" &&
     "$strata" compare "$work/one.exr" "$work/four.exr" --tolerance 1e-4; then
    echo "ok: $scene on 4 devices equals 1 device"
  else
    echo "FAIL: $scene on 4 devices differs from 1 device"
    failures=$((failures + 1))
  fi
done
echo "real data on devices: $((3 - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
