#!/usr/bin/env bash
# strata render on time-varying volumes, end to end: a "files" pattern of raw steps and the blobs
# generator played with --frames all into numbered files, every residency and partition giving the
# same frames, and bad input (missing steps, no frame pattern, budgets) failing with one clear line.
# Usage: time_varying_tests.sh path/to/strata
set -uo pipefail
strata="$1"
source "$(dirname "$0")/check_helpers.sh"

# Three raw 16^3 uint8 steps, each a box of its own value; numbered 5..7 to check the step numbers.
mkdir -p "$work/steps"
for t in 5 6 7; do head -c 4096 /dev/zero | tr '\000' "\\$(printf '%03o' $((t * 30)))" >"$work/steps/t00$t.raw"; done
cat >"$work/files.json" <<'JSON'
{"volume": {"files": "steps/t%03d.raw", "time_steps": [5, 7], "dims": [16, 16, 16], "type": "uint8"},
 "transfer_function": {"points": [[0.0, 0, 0, 0, 0], [1.0, 1.0, 0.8, 0.5, 0.4]]},
 "image": {"width": 24, "height": 20}, "camera": {"eye": [30, -40, 20], "target": [0, 0, 0], "up": [0, 0, 1]}}
JSON
check "a files pattern plays every step" "$strata" render --scene "$work/files.json" --frames all --quiet \
  --out "$work/files/%04d.exr" --stats "$work/files_stats.json"
for t in 5 6 7; do check "frame of step $t is written" test -s "$work/files/000$t.exr"; done
check "steps differ" "$strata" compare "$work/files/0005.exr" "$work/files/0007.exr" --min-difference 1e-3
check "stats name the residency" grep -q '"residency": "cache"' "$work/files_stats.json"
check "stats name the transfer queue" grep -q 'uploads on' "$work/files_stats.json"
check "stats list the frames' steps" grep -q '"frame_steps"' "$work/files_stats.json"
sed 's/"type": "uint8"}/"type": "uint8", "time_step": 1}/' "$work/files.json" >"$work/one_step.json"
check "one step alone" "$strata" render --scene "$work/one_step.json" --quiet --out "$work/step6.exr"
check "equals its frame" "$strata" compare "$work/step6.exr" "$work/files/0006.exr" --tolerance 0

cat >"$work/blobs.json" <<'JSON'
{"volume": {"generator": "blobs", "dims": [32, 28, 24], "time_steps": 5},
 "transfer_function": {"points": [[0.0, 0, 0, 0, 0], [0.2, 0.2, 0.4, 1.0, 0.0], [1.0, 1.0, 0.9, 0.6, 0.3]]},
 "camera": {"eye": [60, -45, 40], "target": [0, 0, 0], "up": [0, 0, 1], "fov_y_deg": 35},
 "image": {"width": 32, "height": 24}, "render": {"step": 0.5, "ert_transmittance": 0}}
JSON
play() {  # play NAME ARGS...: all frames of the blobs scene into $work/NAME/
  check "blobs, $1" "$strata" render --scene "$work/blobs.json" --frames all --quiet --out "$work/$1/%02d.exr" "${@:2}"
}
play cache --residency cache
play stream --residency stream
play async --residency async --prefetch 2
play time --partition time --devices 2 --residency async --prefetch 1
play bricks --devices 2 --bricks-per-device 2 --residency async
for mode in stream async time; do
  for t in 00 02 04; do check "$mode equals cache, step $t" "$strata" compare "$work/cache/$t.exr" "$work/$mode/$t.exr" --tolerance 0; done
done
check "bricks equal cache" "$strata" compare "$work/cache/03.exr" "$work/bricks/03.exr" --tolerance 1e-5
check "--frames 8 loops over 5 steps" "$strata" render --scene "$work/blobs.json" --frames 8 --quiet \
  --out "$work/loop/%02d.exr" --stats "$work/loop.json"
check "looping frames show steps 0..4, 0..2" grep -qE '"frame_steps": \[\s*0,\s*1,\s*2,\s*3,\s*4,\s*0,\s*1,\s*2\s*\]' \
  <(tr -d '\n' <"$work/loop.json")
check "the reference plays the steps too" "$strata" render --scene "$work/blobs.json" --frames all --reference --quiet \
  --out "$work/ref/%02d.exr"
check "reference and GPU agree" "$strata" compare "$work/ref/02.exr" "$work/cache/02.exr" --tolerance 2e-2

expect_command_error "several steps need a frame pattern" 2 'frame pattern such as frames/%04d\.exr' \
  "$strata" render --scene "$work/blobs.json" --frames all --out "$work/x.exr"
expect_command_error "--frames takes a count or all" 2 '--frames: expected a count in \[1, 100000\] or "all", got "many"' \
  "$strata" render --scene "$work/blobs.json" --frames many --out "$work/x.exr"
sed 's/"dims": \[32, 28, 24\]/"dims": [128, 128, 16]/' "$work/blobs.json" >"$work/mid.json"
expect_command_error "cache beyond the budget" 2 '--residency cache: 5 time steps need 2.5 MiB .* use --residency async or stream' \
  "$strata" render --scene "$work/mid.json" --frames all --residency cache --device-memory 1 --quiet --out "$work/b/%d.exr"
check "async shrinks its ring to the budget" bash -c "'$strata' render --scene '$work/mid.json' --frames all \
  --residency async --prefetch 4 --device-memory 1 --out '$work/mid/%d.exr' --stats '$work/mid.json.stats' 2>'$work/mid.err'"
check "and says so" grep -q "residency async: 2 slots per brick fit the budget of 1 MiB" "$work/mid.err"
check "stats give the slots" grep -q '"slots_per_brick": 2' "$work/mid.json.stats"
peak=$(grep -oE '"volume_peak_bytes": [0-9]+' "$work/mid.json.stats" | grep -oE '[0-9]+$')
check "the ring's counted peak is within the budget, two slots of 512 KiB" test "${peak:-0}" -eq 1048576
sed 's/"dims": \[32, 28, 24\]/"dims": [256, 256, 16]/' "$work/blobs.json" >"$work/big.json"
expect_command_error "one step beyond the budget" 2 '--device-memory: one time step needs 2 MiB on device 0' \
  "$strata" render --scene "$work/big.json" --frames all --device-memory 1 --quiet --out "$work/b/%d.exr"
expect_command_error "time partition renders whole steps" 2 '--partition time: .*--bricks-per-device must be 1' \
  "$strata" render --scene "$work/blobs.json" --frames all --partition time --bricks-per-device 2 --quiet --out "$work/b/%d.exr"
rm "$work/steps/t006.raw"
expect_command_error "a missing step names its file" 2 't006\.raw: time step 6 of volume\.files does not exist' \
  "$strata" render --scene "$work/files.json" --frames all --quiet --out "$work/m/%d.exr"
echo '{"volume": {"files": "steps/t.raw", "time_steps": [0, 1], "dims": [16, 16, 16]}}' >"$work/nopattern.json"
expect_command_error "a files pattern needs a conversion" 2 'volume\.files: .*needs exactly one integer conversion' \
  "$strata" render --scene "$work/nopattern.json"
echo '{"volume": {"files": "steps/t%03d.raw", "dims": [16, 16, 16]}}' >"$work/norange.json"
expect_command_error "a files pattern needs its steps" 2 'volume\.time_steps: missing' \
  "$strata" render --scene "$work/norange.json"
# lavapipe has one queue; under the queue-family shim (docs/copy-engine.md) it has a copy engine.
upload_queue='uploads on the compute queue itself'
[[ "${STRATA_LAYERS_BELOW_VALIDATION:-}" == *queue_family_shim* ]] && upload_queue='uploads on copy engine'
check "info names the upload queue" bash -c "'$strata' info | grep -q '$upload_queue'"

echo "time-varying: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
