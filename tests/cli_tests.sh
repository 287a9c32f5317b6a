#!/usr/bin/env bash
# End-to-end checks of the strata command: outputs, stats, and what bad input gets.
# Usage: cli_tests.sh path/to/strata path/to/tests
set -uo pipefail
strata="$1"
here="$2"
source "$here/check_helpers.sh"

expect_error() {  # expect_error NAME CODE PATTERN ARGS...: strata ARGS exits CODE with a one-line error
  local name="$1" code="$2" pattern="$3"; shift 3
  expect_command_error "$name" "$code" "$pattern" "$strata" "$@"
}

# A small render with both outputs and stats.
check "render writes exr, png and stats" "$strata" render --width 64 --height 48 --frames 2 --quiet \
  --out "$work/a.exr" --out "$work/a.png" --stats "$work/a.json"
check "exr exists" test -s "$work/a.exr"
check "png exists" test -s "$work/a.png"
for key in frame_ms frame_ms_min frame_ms_max samples_per_second samples devices width height step; do
  check "stats has $key" grep -q "\"$key\"" "$work/a.json"
done
check "stats width is 64" grep -qE '"width": 64' "$work/a.json"
check "--quiet prints nothing" bash -c "[ -z \"\$('$strata' render --width 16 --height 16 --quiet 2>&1)\" ]"
check "reference renders" "$strata" render --reference --width 32 --height 32 --quiet --out "$work/r.exr"
check "info lists a device" bash -c "'$strata' info | grep -q 'queue family'"

# Sort-last: four devices equal one, the partial files composite to the same image bit for bit, and a
# device lost mid-frame changes nothing in the image.
small=(--width 96 --height 80 --ert-transmittance 0 --quiet)
check "one device" "$strata" render "${small[@]}" --out "$work/one.exr"
check "four devices with partials" "$strata" render "${small[@]}" --devices 4 --bricks-per-device 2 \
  --out "$work/four.exr" --partials "$work/partials"
check "four devices equal one" "$strata" compare "$work/one.exr" "$work/four.exr" --tolerance 1e-5
check "composite the partial files" "$strata" composite --quiet "$work"/partials/*.exr --out "$work/composited.exr"
check "composite reproduces the in-process image exactly" "$strata" compare "$work/four.exr" "$work/composited.exr" \
  --tolerance 0
first_partial=$(ls "$work"/partials/*.exr | head -1)
# The compositing model reads a coverage from the partials and prints a choice for each cell.
check "bench composite-model measures a coverage from partials" bash -c \
  "'$strata' bench composite-model --partials '$work/partials' --ranks 64 4096 --sizes 96 | grep -q 'coverage .partials.'"
check "bench composite-model prints a choice per cell" bash -c \
  "[ \$('$strata' bench composite-model --ranks 2 3 --sizes 64 1024 | grep -cE '\\| (direct|bswap|radix-k|tree) \\(') -eq 8 ]"
expect_error "bench composite-model --partials names a missing folder" 2 '^strata: --partials: .* is not a folder$' \
  bench composite-model --partials "$work/no-such-folder"
expect_error "CompositeRefusesAPartialGivenTwice" 2 'given twice' composite --quiet "$work"/partials/*.exr \
  "$first_partial" --out "$work/twice.exr"
check "four devices again, another render" "$strata" render "${small[@]}" --devices 4 --bricks-per-device 2 \
  --out "$work/four_again.exr" --partials "$work/partials_again"
expect_error "CompositeRefusesPartialsOfTwoRenders" 2 'from another render' composite --quiet \
  $(ls "$work"/partials/*.exr | head -n -1) "$(ls "$work"/partials_again/*.exr | tail -1)" --out "$work/mixed.exr"
expect_error "CompositeRefusesAMissingBrick" 2 'is missing' composite --quiet $(ls "$work"/partials/*.exr | tail -n +2) \
  --out "$work/missing.exr"
check "refused composites write nothing" test ! -e "$work/twice.exr" -a ! -e "$work/mixed.exr" -a ! -e "$work/missing.exr"
echo '{"volume": {"generator": "constant", "dims": [1, 1, 1]}, "image": {"width": 8, "height": 8}}' >"$work/one_voxel.json"
expect_error "MoreDevicesThanAOneVoxelVolumeCanSplit" 2 '7 bricks: a 1x1x1 volume makes at most 1' render \
  --scene "$work/one_voxel.json" --devices 7 --quiet --out "$work/one_voxel.exr"
echo '{"volume": {"generator": "marschner-lobb", "dims": [16, 16, 16]}, "image": {"width": 32, "height": 32}}' \
  >"$work/ml16.json"
expect_error "BricksSmallerThanFourVoxelsAreRefused" 2 '4096 bricks: a 16x16x16 volume makes at most 64' render \
  --scene "$work/ml16.json" --devices 64 --bricks-per-device 64 --quiet --out "$work/ml16.exr"
check "a lost device is survived" env STRATA_FAULT=device-lost:2 "$strata" render "${small[@]}" --devices 4 \
  --out "$work/lost.exr" --stats "$work/lost.json"
check "the survivors' image equals one device's" "$strata" compare "$work/one.exr" "$work/lost.exr" --tolerance 1e-5
check "stats report the lost device" grep -q '"devices_lost": 1' "$work/lost.json"
check "four devices, GPU compositing" "$strata" render "${small[@]}" --devices 4 --blend gpu --out "$work/gpu.exr"
check "GPU compositing equals CPU compositing" "$strata" compare "$work/four.exr" "$work/gpu.exr" --tolerance 1e-6
# --debug bricks: each brick tinted before compositing. compare fails on any NaN or Inf, so the first
# check also says that the tinted image has none; its partial files composite to it exactly.
check "four devices, bricks tinted" "$strata" render "${small[@]}" --devices 4 --bricks-per-device 2 --debug bricks \
  --out "$work/tinted.exr" --partials "$work/tinted_partials"
check "the tinted image differs from the plain one, and is finite" "$strata" compare "$work/four.exr" \
  "$work/tinted.exr" --min-difference 0.05
check "the tinted partials composite to the tinted image" bash -c "'$strata' composite --quiet \
  '$work'/tinted_partials/*.exr --out '$work/tinted_composited.exr' && '$strata' compare '$work/tinted.exr' \
  '$work/tinted_composited.exr' --tolerance 0"
expect_error "DebugTakesOnlyKnownImages" 2 'debug' render --width 8 --height 8 --quiet --debug nonsense \
  --out "$work/nonsense.exr"
expect_error "DebugBricksRefusedWithTheReference" 2 'debug bricks: not supported with --reference' render \
  --width 8 --height 8 --quiet --reference --debug bricks --out "$work/debug_ref.exr"
expect_error "DebugBricksRefusedWithMpi" 2 'debug bricks: not supported with --mpi' render --mpi --debug bricks
check "refused debug renders write nothing" test ! -e "$work/nonsense.exr" -a ! -e "$work/debug_ref.exr"
check "compare writes a difference image" "$strata" compare "$work/four.exr" "$work/tinted.exr" \
  --difference "$work/tint_difference.png" --difference-gain 4
check "the difference image exists" test -s "$work/tint_difference.png"
expect_error "DifferenceImageOfAnUnknownFormat" 2 '--difference .*tint_difference.jpg: unknown image format' compare \
  "$work/four.exr" "$work/tinted.exr" --difference "$work/tint_difference.jpg"
check "no difference image after the refusal" test ! -e "$work/tint_difference.jpg"
# Stereo outputs.
check "stereo separate writes _left and _right" "$strata" render --width 32 --height 24 --quiet --stereo separate \
  --out "$work/st.exr"
check "left eye file" test -s "$work/st_left.exr"
check "right eye file" test -s "$work/st_right.exr"
check "stereo multiview" "$strata" render --width 32 --height 24 --quiet --stereo multiview --out "$work/mv.exr"
check "multiview file has both views" grep -q "right.R" "$work/mv.exr"
expect_error "multiview needs exr" 2 'multi-view EXR' render --quiet --stereo multiview --out "$work/mv.png"
expect_error "unknown stereo mode" 2 'stereo' render --quiet --stereo sideways
expect_error "the old --composite gpu is now --blend gpu" 2 'composite' render --width 8 --height 8 --composite gpu
expect_error "--blend gpu is refused with --mpi" 2 'blend gpu: not supported with --mpi' render --mpi --blend gpu
# Regression (found by fuzzing): a classic NetCDF header that made libnetcdf divide by zero.
cp "$here/data/netcdf_record_dimension_not_first.nc" "$work/fpe.nc"
echo '{"volume": {"file": "fpe.nc", "variable": "z"}}' >"$work/fpe.json"
expect_error "NetCDF header that crashed libnetcdf" 2 'fpe.nc' render --scene "$work/fpe.json" --quiet
STRATA_FAULT=lost:x expect_error "a malformed fault" 2 'STRATA_FAULT' render --width 8 --height 8 --quiet

# Bad input: one line, exit 2, nothing written.
echo '{"volume": {"generator": "constant", "dims": [4, 4, 4]}, "render": {"step": -1}}' >"$work/neg.json"
expect_error "negative step" 2 'render.step' render --scene "$work/neg.json" --out "$work/neg.png"
check "no image after an error" test ! -e "$work/neg.png"
echo '{"volume": {"generator": "constant", "dims": [4, 4, 4]}, "camera": {"fovy": 30}}' >"$work/unknown.json"
expect_error "unknown key" 2 'camera.fovy' render --scene "$work/unknown.json"
echo '{"volume": ' >"$work/broken.json"
expect_error "broken JSON" 2 'broken.json' render --scene "$work/broken.json"
echo '{"volume": {"file": "missing.raw", "dims": [4, 4, 4], "type": "uint8"}}' >"$work/missing.json"
expect_error "missing volume file" 2 'missing.raw' render --scene "$work/missing.json"
head -c 10 /dev/zero >"$work/short.raw"
echo '{"volume": {"file": "short.raw", "dims": [4, 4, 4], "type": "uint8"}}' >"$work/short.json"
expect_error "truncated raw file" 2 'short.raw' render --scene "$work/short.json"
expect_error "unknown flag" 2 'bogus' render --bogus
expect_error "unknown output format" 2 'jpg' render --out "$work/x.jpg"

# Volume files (docs/formats.md): each bad file gets one line naming it, exit 2, and no image.
vf="$work/vf"
mkdir -p "$vf"
nrrd_head() {  # nrrd_head TYPE SIZES ENCODING [EXTRA FIELD LINE]: the header and its blank line
  printf 'NRRD0004\ntype: %s\ndimension: 3\nsizes: %s\nendian: little\nencoding: %s\n' "$1" "$2" "$3"
  if [ -n "${4:-}" ]; then printf '%s\n' "$4"; fi
  printf '\n'
}
scene_for() {  # scene_for NAME VOLUME-JSON: writes $vf/NAME.json
  echo "{\"volume\": $2, \"image\": {\"width\": 16, \"height\": 16}}" >"$vf/$1.json"
}
bad_volume() {  # bad_volume NAME FILE PATTERN: a scene naming FILE must fail with PATTERN and write nothing
  scene_for "$1" "{\"file\": \"$2\"}"
  expect_error "$1" 2 "$3" render --scene "$vf/$1.json" --out "$vf/$1.png"
  check "no image after $1" test ! -e "$vf/$1.png"
}
{ nrrd_head uint16 "4 4 4" raw; head -c 100 /dev/zero; } >"$vf/short.nrrd"
bad_volume "truncated nrrd" short.nrrd 'short\.nrrd: size [0-9]+ bytes, but a [0-9]+-byte header and dims 4x4x4 of uint16 need'
{ nrrd_head uint8 "2 2 2" raw; head -c 9 /dev/zero; } >"$vf/long.nrrd"
bad_volume "header and data sizes disagree" long.nrrd 'long\.nrrd: size .* need'
nrrd_head uint8 "65536 65536 65536" raw >"$vf/huge.nrrd"
bad_volume "dims whose product overflows" huge.nrrd 'huge\.nrrd: dims 65536x65536x65536 of uint8 need 281474976710656 bytes, more than the 16 GiB limit'
nrrd_head uint8 "4 0 4" raw >"$vf/zero.nrrd"
bad_volume "zero dims" zero.nrrd 'zero\.nrrd: sizes 4 0 4 must each be in \[1, 65536\]'
nrrd_head uint8 "4 -4 4" raw >"$vf/negative.nrrd"
bad_volume "negative dims" negative.nrrd 'negative\.nrrd: sizes 4 -4 4 must'
{ nrrd_head uint8 "1 1 1" raw "spacings: 1 -0.5 1"; printf 'A'; } >"$vf/spacing.nrrd"
bad_volume "negative spacing" spacing.nrrd 'spacing\.nrrd: spacing 1 -0.5 1: each must be a finite number > 0'
# A DICOM file whose pixel data declares 60 bytes and holds 4: preamble, DICM, a meta group naming
# explicit VR little endian, then (7FE0,0010) OW.
{ head -c 128 /dev/zero; printf 'DICM\002\000\000\000UL\004\000\034\000\000\000\002\000\020\000UI\024\0001.2.840.10008.1.2.1\000'
  printf '\340\177\020\000OW\000\000\074\000\000\000abcd'; } >"$vf/cut.dcm"
bad_volume "DICOM pixel data cut short" cut.dcm 'cut\.dcm: element \(7FE0,0010\) at byte 172 declares 60 bytes, more than the file holds'
printf 'NDims = 3\nDimSize = 1 1 1\nElementType = MET_UCHAR\nElementSpacing = 0 1 1\nElementDataFile = LOCAL\nA' >"$vf/zero.mha"
bad_volume "zero spacing" zero.mha 'zero\.mha: spacing 0 1 1'
{ nrrd_head int64 "1 1 1" raw; printf 'ABCDEFGH'; } >"$vf/int64.nrrd"
bad_volume "unsupported type" int64.nrrd 'int64\.nrrd: voxel type int64 is not supported'
{ nrrd_head uint8 "8 8 8" gzip; printf '\037\213\010\000\000\000\000\000\000\003garbage, not deflate data'; } >"$vf/corrupt.nrrd"
bad_volume "corrupt gzip" corrupt.nrrd 'corrupt\.nrrd: corrupt gzip data'
{ nrrd_head uint8 "8 8 8" gzip; head -c 512 /dev/zero | gzip -c | head -c 20; } >"$vf/cut.nrrd"
bad_volume "truncated gzip" cut.nrrd 'cut\.nrrd: gzip data is truncated'
nrrd_head uint8 "2 2 2" raw "data file: gone.raw" >"$vf/detached.nhdr"
bad_volume "missing detached data file" detached.nhdr 'detached\.nhdr: data file .*gone\.raw: cannot open volume file'
{ nrrd_head float "2 1 1" raw; printf '\000\000\200\077\000\000\300\177'; } >"$vf/nan.nrrd"
bad_volume "NaN voxel" nan.nrrd 'nan\.nrrd: voxel \(1, 0, 0\) is NaN; Strata rejects non-finite voxels'
{ nrrd_head float "2 1 1" raw; printf '\000\000\200\177\000\000\200\077'; } >"$vf/inf.nrrd"
bad_volume "Inf voxel" inf.nrrd 'inf\.nrrd: voxel \(0, 0, 0\) is \+Inf'
bad_volume "scene names a missing file" missing.nii.gz 'missing\.nii\.gz: cannot open volume file'
echo "plain text" >"$vf/text.nii"
bad_volume "not the format its name says" text.nii 'text\.nii: not a NIfTI file'
echo "????" >"$vf/mystery.vol"
bad_volume "unknown format" mystery.vol 'mystery\.vol: unknown format'
{ nrrd_head uint8 "2 2 2" raw "spacings: 1 1 1"; printf 'ABCDEFGH'; } >"$vf/good.nrrd"
scene_for "step" '{"file": "good.nrrd", "time_step": 1}'
expect_error "time step out of range" 2 'good\.nrrd: volume\.time_step 1 is out of range' render --scene "$vf/step.json"
scene_for "dims for a header" '{"file": "good.nrrd", "dims": [2, 2, 2]}'
expect_error "dims for a header format" 2 'volume\.dims: not a key of a NRRD file' render --scene "$vf/dims for a header.json"
echo '{"volume": {"file": "good.nrrd"}, "spacing": [2, 2, 2], "image": {"width": 16, "height": 16}}' >"$vf/over.json"
check "a header format renders" bash -c "'$strata' render --scene '$vf/over.json' --out '$vf/over.png' 2>'$vf/over.err'"
check "a scene's spacing over the header's warns" \
  grep -q "strata: warning: .*good\.nrrd: the scene's spacing \[2, 2, 2\] overrides the file's \[1, 1, 1\]" "$vf/over.err"
check "the image is written" test -s "$vf/over.png"

# --device-memory budgets the volume slots, counted as they are allocated (docs/performance.md). A
# budget under one brick names the smallest that holds one: before any voxel is made (1 MiB), or once
# the driver's padding is known (2 MiB: 2 MB of texels, 2.44 MiB allocated on lavapipe). The budget
# named renders, and the stats show the volume's peak within it.
echo '{"volume": {"generator": "marschner-lobb", "dims": [100, 100, 100]}}' >"$work/budget.json"
for mb in 1 2; do
  expect_error "a budget of $mb MiB under one brick names the smallest that holds one" 2 \
    '^strata: --device-memory: one time step needs .*, and one brick with its ghost layers needs .*: the smallest budget that holds one brick is --device-memory [0-9]+; or use more devices' \
    render --scene "$work/budget.json" --device-memory "$mb" --width 16 --height 16 --quiet
done
smallest=$(grep -oE 'holds one brick is --device-memory [0-9]+' "$work/err" | grep -oE '[0-9]+$')
check "the smallest budget named renders" "$strata" render --scene "$work/budget.json" --device-memory "${smallest:-0}" \
  --width 16 --height 16 --quiet --out "$work/budget.exr" --stats "$work/budget.stats"
budget_number() { grep -oE "\"$1\": [0-9]+" "$work/budget.stats" | head -1 | grep -oE '[0-9]+$'; }
peak=$(budget_number volume_peak_bytes); budget=$(budget_number budget_bytes)
check "the volume's peak is within the budget" test "${peak:-1}" -le "${budget:-0}"
check "the ledger saw every voxel (2 bytes each)" test "${peak:-0}" -ge 2000000

echo "cli: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
