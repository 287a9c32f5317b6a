#!/usr/bin/env bash
# Nothing is written when a run fails (README): every output of a run (images, stereo files, partials,
# --stats, frame sequences, `strata composite --out`) appears together or not at all, and the folders
# a failed run made are gone. Full disks come two ways: a file size limit (`ulimit -f`, writes fail with
# EFBIG), which needs no privileges and always runs, and a small tmpfs in a private mount namespace
# (ENOSPC), which runs where `unshare` works and says so where it does not. Also the frame pattern
# rule (frame_plan.hpp) and time series checked before the first frame.
# Usage: output_files_tests.sh path/to/strata
set -uo pipefail
strata="$1"
source "$(dirname "$0")/check_helpers.sh"

empty() { [ -d "$1" ] && [ -z "$(find "$1" -mindepth 1)" ]; }  # a folder with nothing in it, hidden files included
no_temporaries() { [ -z "$(find "$1" -name '.*.tmp')" ]; }

# with_file_limit KIB COMMAND...: COMMAND with files limited to KIB KiB; SIGXFSZ ignored so a write past
# the limit fails with EFBIG instead of killing the process.
with_file_limit() {
  local kib="$1"; shift
  bash -c 'ulimit -f "$1"; trap "" XFSZ; shift; exec "$@"' sh "$kib" "$@"
}

# Four 8^3 uint8 steps: 0..2 empty (tiny images), 3 noise (the largest image by far; perl is essential
# in Debian, and its seeded generator makes the noise the same on every run).
mkdir -p "$work/steps"
for t in 0 1 2; do head -c 512 /dev/zero >"$work/steps/t$t.raw"; done
perl -e 'srand(7); print map { chr(int(rand(256))) } 1 .. 512' >"$work/steps/t3.raw"
cat >"$work/series.json" <<'JSON'
{"volume": {"files": "steps/t%d.raw", "time_steps": [0, 3], "dims": [8, 8, 8], "type": "uint8"},
 "transfer_function": {"points": [[0.0, 0, 0, 0, 0], [1.0, 1.0, 0.8, 0.5, 2]]},
 "image": {"width": 64, "height": 64}, "camera": {"eye": [15, -20, 10], "target": [0, 0, 0], "up": [0, 0, 1]}}
JSON
small=(--width 16 --height 16 --quiet)
out="$work/o"
mkdir -p "$out"

# --- Failures found before any work: nothing is written, nothing is created.
expect_command_error "image and stats where stats cannot be written" 2 '^strata: --stats /proc/s\.json: cannot create files in /proc' \
  "$strata" render "${small[@]}" --out "$out/a.png" --stats /proc/s.json
check "the image of a run whose stats failed is not left" empty "$out"
mkdir "$out/d.png"
expect_command_error "a second --out that is a folder" 2 '^strata: --out .*/d\.png: is a folder$' \
  "$strata" render "${small[@]}" --out "$out/a.png" --out "$out/d.png"
check "the first --out is not left" test ! -e "$out/a.png"
rmdir "$out/d.png"
expect_command_error "--stats on a device is refused" 2 '^strata: --stats /dev/full: not a regular file' \
  "$strata" render "${small[@]}" --out "$out/a.png" --stats /dev/full
check "the image of a run whose --stats is /dev/full is not left" empty "$out"
echo '{"volume": {"file": "missing.raw", "dims": [4, 4, 4], "type": "uint8"}}' >"$work/missing.json"
expect_command_error "a missing volume with new output folders" 2 'missing\.raw: cannot open volume file' \
  "$strata" render --scene "$work/missing.json" --quiet --out "$out/new/deeper/a.png" --stats "$out/new/s.json" \
  --partials "$out/parts"
check "output folders are not created before the volume loads" empty "$out"
touch "$out/file"
expect_command_error "--partials naming a file" 2 '^strata: --partials .*/file/brick_0000\.exr: .*/file is not a folder$' \
  "$strata" render "${small[@]}" --out "$out/a.exr" --partials "$out/file"
rm "$out/file"

# --- Frame patterns (frame_plan.hpp): only in the file name; a one-step run writes its step's number.
expect_command_error "a frame pattern in a folder" 2 '^strata: --out .*/f%d/x\.png: a frame pattern may only be in the file name' \
  "$strata" render --scene "$work/series.json" --frames all --quiet --out "$out/f%d/x.png"
check "no folder named after the pattern" empty "$out"
check "a pattern on a static volume" "$strata" render "${small[@]}" --frames all --out "$out/static/%03d.exr"
check "writes one file, step 0" bash -c "[ \"\$(ls -A '$out/static')\" = 000.exr ]"
sed 's/"type": "uint8"}/"type": "uint8", "time_step": 2}/' "$work/series.json" >"$work/one_step.json"
sed 's/"time_steps": \[0, 3\]/"time_steps": [5, 8]/; s|steps/t%d|steps5/t%d|' "$work/one_step.json" >"$work/numbered.json"
mkdir -p "$work/steps5"
for t in 0 1 2 3; do cp "$work/steps/t$t.raw" "$work/steps5/t$((t + 5)).raw"; done
check "a pattern on one step of a files pattern" "$strata" render --scene "$work/numbered.json" --frames all --quiet \
  --out "$out/one/%02d.png"
check "is named with the scene's step number (5 + 2)" bash -c "[ \"\$(ls -A '$out/one')\" = 07.png ]"
rm -rf "$out"/*

# --- Cosmetic: files counted once; sizes in their unit.
check "--frames 9 over 4 steps" bash -c "'$strata' render --scene '$work/series.json' --frames 9 --width 8 --height 8 \
  --out '$out/loop/%d.png' >'$work/loop.out' 2>'$work/loop.err'"
check "reports the 4 files that exist" bash -c "[ \"\$(grep -c '^wrote ' '$work/loop.out')\" = 4 ] && [ \"\$(ls -A '$out/loop' | wc -l)\" = 4 ]"
# A step's size is what the driver allocates for its image (lavapipe pads rows to 64 bytes: 4 KiB for
# 512 voxels), said in KiB, not rounded to 0 MiB.
check "the residency line gives KiB steps in KiB" grep -Eq 'residency auto: cache \(4 steps of [0-9]+ KiB on device 0' "$work/loop.err"
rm -rf "$out"/*

# --- MPI: only rank 0 writes, so only rank 0 makes the --out folder (each rank in its own folder here).
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_plm_rsh_agent=false
export OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_hwloc_base_binding_policy=none
mkdir -p "$work/rank0" "$work/rank1"
rank_args=(render --mpi "${small[@]}" --out out/a.png)
check "MPI ranks in their own folders" timeout 120 mpirun --allow-run-as-root --oversubscribe \
  -np 1 -wdir "$work/rank0" "$strata" "${rank_args[@]}" : -np 1 -wdir "$work/rank1" "$strata" "${rank_args[@]}"
check "rank 0 writes the image" test -s "$work/rank0/out/a.png"
check "rank 1 makes no --out folder" empty "$work/rank1"

# --- Time series: every step's header is checked before the first frame.
head -c 500 /dev/zero >"$work/steps/t2.raw"
for mode in stream async cache; do
  expect_command_error "a truncated middle step, $mode residency" 2 '^strata: .*t2\.raw: size 500 bytes, but dims 8x8x8 of uint8 need 512 bytes$' \
    "$strata" render --scene "$work/series.json" --frames all --residency "$mode" --out "$out/frames/%02d.png"
  check "no frame of a truncated series is left ($mode)" empty "$out"
done
head -c 512 /dev/zero >"$work/steps/t2.raw"
nrrd() { printf 'NRRD0004\ntype: uint8\ndimension: 3\nsizes: %s\nencoding: %s\n\n' "$1" "$2"; }
mkdir -p "$work/nrrd"
for t in 0 1 3; do { nrrd "8 8 8" raw; head -c 512 /dev/zero; } >"$work/nrrd/t$t.nrrd"; done
{ nrrd "8 8 4" raw; head -c 256 /dev/zero; } >"$work/nrrd/t2.nrrd"
echo '{"volume": {"files": "nrrd/t%d.nrrd", "time_steps": [0, 3]}, "image": {"width": 16, "height": 16}}' >"$work/nrrd.json"
expect_command_error "a resized middle step, found before the first frame" 2 '^strata: .*t2\.nrrd: time step 2 is 8x8x4 uint8, but the first step is 8x8x8 uint8$' \
  "$strata" render --scene "$work/nrrd.json" --frames all --residency stream --out "$out/frames/%02d.png"
check "no frame of a resized series is left" empty "$out"
# A compressed step's length is known only by inflating it: found when read, after earlier frames.
{ nrrd "8 8 8" gzip; head -c 512 /dev/zero | gzip -c | head -c 20; } >"$work/nrrd/t2.nrrd"
expect_command_error "a truncated compressed middle step" 2 't2\.nrrd: gzip data is truncated' \
  "$strata" render --scene "$work/nrrd.json" --frames all --residency stream --quiet --out "$out/frames/%02d.png" \
  --stats "$out/s.json"
check "the frames before a bad compressed step are not left" empty "$out"

# --- Full disks, by a file size limit (always runs).
expect_command_error "file limit: a later frame fails" 2 '^strata: .*/frames/03\.png: File too large$' \
  with_file_limit 4 "$strata" render --scene "$work/series.json" --frames all --width 96 --height 96 --quiet \
  --out "$out/new/frames/%02d.png"
check "file limit: no frame and no folder is left" empty "$out"
# 500 frames make a stats file of a few KiB, larger than any 8x8 image or partial.
expect_command_error "file limit: stats fail after the images and partials" 2 '^strata: .*/run/s\.json: File too large$' \
  with_file_limit 3 "$strata" render --width 8 --height 8 --frames 500 --devices 2 --quiet --out "$out/run/a.exr" \
  --out "$out/run/a.png" --partials "$out/run/parts" --stats "$out/run/s.json"
check "file limit: no image, partial or folder is left" empty "$out"
expect_command_error "file limit: a truncated EXR" 2 '^strata: .*/big\.exr: File too large$' \
  with_file_limit 8 "$strata" render --width 128 --height 128 --quiet --out "$out/big.exr" --out "$out/small.png"
check "file limit: neither image is left" empty "$out"
expect_command_error "file limit: a multi-view EXR" 2 '^strata: .*/mv\.exr: File too large$' \
  with_file_limit 8 "$strata" render --width 128 --height 128 --quiet --stereo multiview --out "$out/mv.exr"
check "file limit: no multi-view EXR is left" empty "$out"
expect_command_error "file limit: stereo separate" 2 '^strata: .*/st_(left|right)\.exr: File too large$' \
  with_file_limit 8 "$strata" render --width 128 --height 128 --quiet --stereo separate --out "$out/st.exr"
check "file limit: no eye is left" empty "$out"
check "partials to composite" "$strata" render "${small[@]}" --devices 2 --partials "$work/parts" --out "$work/parts.exr"
expect_command_error "file limit: strata composite --out" 2 '^strata: .*/c\.(png|exr): File too large$' \
  with_file_limit 1 "$strata" composite --quiet "$work"/parts/*.exr --out "$out/c.png" --out "$out/c.exr"
check "file limit: composite leaves nothing" empty "$out"
# bench sweep: results.csv fits, results.json (about 3.5 KiB) does not; the reference cache is kept.
expect_command_error "file limit: bench sweep" 2 '^strata: .*/sweep/results\.json: File too large$' \
  with_file_limit 3 "$strata" bench sweep --scenes "$(dirname "$0")/../scenes/default.json" --size 16 --steps 1 \
  --ert 0 --frames 1 --quiet --out "$out/sweep"
check "file limit: no sweep result is left" bash -c "[ ! -e '$out/sweep/results.csv' ] && [ -z \"\$(find '$out' -name '.*.tmp')\" ]"
rm -rf "$out/sweep"

# --- Full disks, by a small tmpfs (ENOSPC), where a private mount namespace can be made.
unshare_cmd=()
mkdir -p "$work/probe"
for candidate in "unshare --mount" "unshare --user --map-root-user --mount"; do
  if $candidate sh -c 'mount -t tmpfs -o size=8k tmpfs "$1"' sh "$work/probe" 2>/dev/null; then
    read -r -a unshare_cmd <<<"$candidate"
    break
  fi
done
# on_small_disk SIZE COMMAND...: COMMAND with a SIZE tmpfs on $out; what is left on it goes to $work/left.
on_small_disk() {
  local size="$1"; shift
  "${unshare_cmd[@]}" sh -c 'mount -t tmpfs -o "size=$1" tmpfs "$2" || exit 99; out="$2" left="$3"; shift 3
    "$@"; rc=$?; find "$out" -mindepth 1 >"$left"; exit $rc' sh "$size" "$out" "$work/left" "$@"
}
nothing_left() { [ ! -s "$work/left" ]; }
if [ ${#unshare_cmd[@]} -eq 0 ]; then
  echo "note: no private mount namespace here (unshare failed): the tmpfs checks did not run; the file-limit checks did"
else
  # tmpfs counts whole pages: each small file (an 8x8 or blank image, the stats) takes one 4 KiB page.
  expect_command_error "full disk: stats fail after two images" 2 '^strata: .*/s\.json: No space left on device$' \
    on_small_disk 8k "$strata" render --width 8 --height 8 --quiet --out "$out/a.png" --out "$out/a.exr" \
    --stats "$out/s.json"
  check "full disk: no image is left" nothing_left
  expect_command_error "full disk: a later frame fails" 2 '^strata: .*/frames/03\.png: No space left on device$' \
    on_small_disk 12k "$strata" render --scene "$work/series.json" --frames all --quiet --out "$out/frames/%02d.png"
  check "full disk: no frame and no folder is left" nothing_left
  expect_command_error "full disk: partials" 2 'No space left on device$' \
    on_small_disk 12k "$strata" render "${small[@]}" --devices 4 --out "$out/a.exr" --partials "$out/parts"
  check "full disk: no partial is left" nothing_left
  expect_command_error "full disk: a truncated PNG" 2 '^strata: .*/big\.png: No space left on device$' \
    on_small_disk 8k "$strata" render --width 128 --height 128 --quiet --out "$out/big.png"
  check "full disk: nothing is left" nothing_left
  check "full disk: a run that fits" on_small_disk 64k "$strata" render "${small[@]}" --out "$out/a.png" \
    --stats "$out/s.json"
  left_names() { [ "$(sed 's|.*/||' "$work/left" | sort | tr '\n' ' ')" = "$1" ]; }
  check "full disk: the run that fits leaves its files and no temporaries" left_names 'a.png s.json '
fi

# --- Success writes everything, and no temporary file stays.
check "every kind of output" "$strata" render "${small[@]}" --devices 2 --out "$out/ok/a.exr" --out "$out/ok/a.png" \
  --partials "$out/ok/parts" --stats "$out/ok/s.json"
for f in a.exr a.png s.json parts/brick_0000.exr parts/brick_0001.exr; do check "wrote $f" test -s "$out/ok/$f"; done
check "the stats are JSON" grep -q '"frame_ms"' "$out/ok/s.json"
check "stereo separate and multiview" bash -c "'$strata' render ${small[*]} --stereo separate --out '$out/ok/st.png' &&
  '$strata' render ${small[*]} --stereo multiview --out '$out/ok/mv.exr'"
for f in st_left.png st_right.png mv.exr; do check "wrote $f" test -s "$out/ok/$f"; done
check "frames" "$strata" render --scene "$work/series.json" --frames all --quiet --out "$out/ok/frames/%02d.exr"
for t in 00 01 02 03; do check "wrote frame $t" test -s "$out/ok/frames/$t.exr"; done
check "composite" "$strata" composite --quiet "$out"/ok/parts/*.exr --out "$out/ok/c.exr"
check "composite equals the render" "$strata" compare "$out/ok/a.exr" "$out/ok/c.exr" --tolerance 0
check "a second run replaces the files" "$strata" render "${small[@]}" --devices 2 --out "$out/ok/a.exr" \
  --stats "$out/ok/s.json"
check "no temporary file is left" no_temporaries "$out"

echo "output files: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
