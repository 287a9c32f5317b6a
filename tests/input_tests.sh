#!/usr/bin/env bash
# Hostile input, end to end: files that are not files (FIFOs, devices, folders), headers that declare far
# more than the file holds or than the host and devices can take, gzip bombs, numbers the ray caster's
# float arithmetic cannot hold, and flags and JSON that used to pass without a word. Each must exit 2
# with one line naming the file, key or flag, quickly: every command runs under a time bound, so a
# regression that blocks or grinds fails here instead of hanging the suite.
# Usage: input_tests.sh path/to/strata
set -uo pipefail
strata="$1"
source "$(dirname "$0")/check_helpers.sh"

# expect_error NAME SECONDS PATTERN ARGS...: strata ARGS exits 2 within SECONDS with one line matching PATTERN.
expect_error() {
  local name="$1" seconds="$2" pattern="$3"; shift 3
  expect_command_error "$name" 2 "$pattern" timeout "$seconds" "$strata" "$@"
}
# expect_limited_error NAME SECONDS KIB PATTERN ARGS...: the same under ulimit -v KIB (an address-space limit).
# AddressSanitizer reserves terabytes of shadow address space at start, so a sanitizer build cannot run
# under ulimit -v or -d at all; there ASan's own cap on one allocation stands in for the limit (an
# attempt to allocate more aborts, exit 134), which still proves the refusal comes before the allocation.
# The list is read whole (grep -q would stop at the match, and ldd, still writing, would die of SIGPIPE:
# under pipefail that read as "not sanitized" once in a loaded CI run).
if ldd "$strata" 2>/dev/null | grep libasan >/dev/null; then sanitized=1; else sanitized=0; fi
expect_limited_error() {
  local name="$1" seconds="$2" kib="$3" pattern="$4"; shift 4
  if [ "$sanitized" = 1 ]; then
    expect_command_error "$name" 2 "$pattern" timeout "$seconds" \
      env ASAN_OPTIONS="${ASAN_OPTIONS:-}:max_allocation_size_mb=$((kib / 1024)):allocator_may_return_null=0" \
      "$strata" "$@"
  else
    expect_command_error "$name" 2 "$pattern" timeout "$seconds" bash -c "ulimit -v $kib; exec \"\$0\" \"\$@\"" "$strata" "$@"
  fi
}
# expect_rlimit_error: the same, for a check whose subject is the address-space limit itself (the message
# reports it); it needs ulimit, so only the regular build of the same CI run can host it.
expect_rlimit_error() {
  if [ "$sanitized" = 1 ]; then echo "not under AddressSanitizer (needs ulimit -v): $1"; return; fi
  expect_limited_error "$@"
}
small=(--width 8 --height 8 --quiet --out "$work/out.png")
scene() {  # scene NAME JSON: writes $work/NAME.json
  printf '%s' "$2" >"$work/$1.json"
}
sphere='"volume": {"generator": "sphere", "dims": [8, 8, 8]}'

# ---------------------------------------------------------------- files that are not regular files
fifo_pattern='cannot open .*: not a regular file \(a FIFO\)'
mkfifo "$work/scene.fifo"
expect_error "a FIFO as --scene is refused" 10 "scene\.fifo: cannot open scene file: not a regular file \(a FIFO\)" \
  render --scene "$work/scene.fifo" "${small[@]}"
expect_error "/dev/null as --scene is refused" 10 'not a regular file \(a character device\)' \
  render --scene /dev/null "${small[@]}"
for name in v.nrrd v.nhdr v.nii v.nii.gz v.mha v.mhd v.nc v.inv3 v.vol; do
  mkfifo "$work/$name"
  scene "fifo-$name" "{\"volume\": {\"file\": \"$name\"}}"
  expect_error "a FIFO as volume file $name is refused" 10 "$name: $fifo_pattern" \
    render --scene "$work/fifo-$name.json" "${small[@]}"
done
scene fifo-raw '{"volume": {"file": "v.vol", "dims": [2, 2, 2]}}'
expect_error "a FIFO as a raw volume described by the scene is refused" 10 "v\.vol: $fifo_pattern" \
  render --scene "$work/fifo-raw.json" "${small[@]}"
scene zero '{"volume": {"file": "/dev/zero", "dims": [2, 2, 2]}}'
expect_error "/dev/zero as a volume file is refused" 10 'not a regular file \(a character device\)' \
  render --scene "$work/zero.json" "${small[@]}"
printf 'ABCDEFGH' >"$work/side.raw"
mkfifo "$work/side.raw.json"
scene fifo-sidecar '{"volume": {"file": "side.raw"}}'
expect_error "a FIFO as a sidecar is refused" 10 "side\.raw\.json: cannot open sidecar file: not a regular file" \
  render --scene "$work/fifo-sidecar.json" "${small[@]}"
mkfifo "$work/data.fifo"
printf 'NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: data.fifo\n\n' >"$work/detached.nhdr"
scene fifo-nhdr-data '{"volume": {"file": "detached.nhdr"}}'
expect_error "a FIFO as a NRRD's data file is refused" 10 "data file .*data\.fifo: $fifo_pattern" \
  render --scene "$work/fifo-nhdr-data.json" "${small[@]}"
printf 'NDims = 3\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = data.fifo\n' >"$work/detached.mhd"
scene fifo-mhd-data '{"volume": {"file": "detached.mhd"}}'
expect_error "a FIFO as a MetaImage ElementDataFile is refused" 10 "data file .*data\.fifo: $fifo_pattern" \
  render --scene "$work/fifo-mhd-data.json" "${small[@]}"
mkdir -p "$work/series"
printf 'NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\nABCDEFGH' >"$work/series/t0.nrrd"
mkfifo "$work/series/t1.nrrd"
scene fifo-series '{"volume": {"file": "series"}}'
expect_error "a FIFO as a step of a folder series is refused" 10 "t1\.nrrd: $fifo_pattern" \
  render --scene "$work/fifo-series.json" "${small[@]}"
scene fifo-pattern '{"volume": {"files": "series/t%d.nrrd", "time_steps": [0, 1]}}'
expect_error "a FIFO as a step of a files pattern is refused" 10 "t1\.nrrd: $fifo_pattern" \
  render --scene "$work/fifo-pattern.json" "${small[@]}"
mkfifo "$work/image.exr"
expect_error "a FIFO as a compare input is refused" 10 "image\.exr: cannot open image: not a regular file \(a FIFO\)" \
  compare "$work/image.exr" "$work/image.exr"
expect_error "a FIFO as a composite input is refused" 10 "image\.exr: cannot open image: not a regular file \(a FIFO\)" \
  composite "$work/image.exr" --out "$work/c.exr"
scene plain "{$sphere}"
ln -s "$work/plain.json" "$work/link.json"
check "a symbolic link to a scene file is read" timeout 60 "$strata" render --scene "$work/link.json" "${small[@]}"

# ---------------------------------------------------------------- declared sizes against what is there
nrrd_gzip_head() {  # nrrd_gzip_head SIZES: an attached NRRD header of gzip uint8 data
  printf 'NRRD0004\ntype: uint8\ndimension: 3\nsizes: %s\nencoding: gzip\n\n' "$1"
}
# 1 GiB of zeros as 16 gzip members of 64 MiB each (gzip reads concatenated members as one stream).
head -c $((64 << 20)) /dev/zero | gzip -9 >"$work/64m.gz"
bomb() { for _ in $(seq 16); do cat "$work/64m.gz"; done; }
{ nrrd_gzip_head "4 4 4"; bomb; } >"$work/bomb.nrrd"
scene bomb '{"volume": {"file": "bomb.nrrd"}}'
expect_error "a gzip bomb after a small declared volume is not inflated to its end" 2 \
  'bomb\.nrrd: decompressed data goes on past the 64 bytes that dims 4x4x4 of uint8 need' \
  render --reference --scene "$work/bomb.json" "${small[@]}"
{ nrrd_gzip_head "2048 2048 4096"; head -c 1000000 /dev/urandom | gzip -1; } >"$work/claims.nrrd"
scene claims '{"volume": {"file": "claims.nrrd"}}'
expect_limited_error "a 1 MB gzip file declaring 16 GiB is refused without allocating (ulimit -v 4000000)" 10 4000000 \
  'claims\.nrrd: dims 2048x2048x4096 of uint8 need 17179869184 bytes, but 10[0-9]{5} bytes of gzip data hold at most' \
  render --reference --scene "$work/claims.json" "${small[@]}"
{ nrrd_gzip_head "1024 1024 1024"; bomb; } >"$work/gig.nrrd"
scene gig '{"volume": {"file": "gig.nrrd"}}'
expect_rlimit_error "a plausible 1 GiB gzip volume over the host memory limit is refused before it is read" 10 1000000 \
  'gig\.nrrd: dims 1024x1024x1024 of uint8 need 1 GiB of host memory, more than the .* available' \
  render --reference --scene "$work/gig.json" "${small[@]}"
{ printf 'NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2048 2048 4096\nencoding: raw\n\n'; head -c 1000000 /dev/zero; } \
  >"$work/short.nrrd"
scene short '{"volume": {"file": "short.nrrd"}}'
expect_limited_error "a 1 MB raw file declaring 16 GiB is refused by its size without allocating (ulimit -v 4000000)" 10 \
  4000000 'short\.nrrd: size 1000.* bytes, but a .*-byte header and dims 2048x2048x4096 of uint8 need' \
  render --reference --scene "$work/short.json" "${small[@]}"
scene huge-generator '{"volume": {"generator": "marschner-lobb", "dims": [2048, 2048, 2048]}}'
expect_rlimit_error "a generated volume over the host memory limit is refused before it is filled" 10 4000000 \
  'huge-generator\.json: volume\.dims: 2048x2048x2048 voxels of uint8 need 8 GiB of host memory, more than' \
  render --reference --scene "$work/huge-generator.json" "${small[@]}"
scene huger-generator '{"volume": {"generator": "marschner-lobb", "dims": [8192, 8192, 8192]}}'
expect_limited_error "a generated volume over the 16 GiB volume limit is refused before it is filled" 10 4000000 \
  'huger-generator\.json: volume\.dims: 8192x8192x8192 voxels of uint8 need 549755813888 bytes, more than the 16 GiB limit' \
  render --reference --scene "$work/huger-generator.json" "${small[@]}"
scene wide '{"volume": {"generator": "constant", "dims": [65536, 65536, 4]}}'
expect_error "a generated volume beyond the 3D image limit is refused before it is filled" 20 \
  'wide\.json: volume\.dims: 65536x65536x4 voxels need bricks of at most [0-9]+ voxels a side .*, but the render has 1 ' \
  render --scene "$work/wide.json" "${small[@]}"
scene gigabyte '{"volume": {"generator": "marschner-lobb", "dims": [1024, 1024, 1024]}}'
expect_error "a volume over --device-memory is refused before it is generated" 20 \
  '^strata: --device-memory: one time step needs .* on device 0, more than its budget of 16 MiB' \
  render --scene "$work/gigabyte.json" --device-memory 16 "${small[@]}"

# ---------------------------------------------------------------- numbers the ray caster cannot hold
expect_error "--step 1e-9 names the flag and prints %g" 20 '^strata: --step: 1e-09 is too small for this view: rays reach 9 ' \
  render --step 1e-9 --scene "$work/plain.json" "${small[@]}"
scene tiny-step "{$sphere, \"render\": {\"step\": 1e-9}}"
expect_error "render.step 1e-9 names the scene file and key" 20 'tiny-step\.json: render\.step: 1e-09 is too small' \
  render --scene "$work/tiny-step.json" "${small[@]}"
scene far-eye "{$sphere, \"camera\": {\"eye\": [0, -1e30, 0]}}"
expect_error "an eye at 1e30 blames camera.eye, not the step" 20 'far-eye\.json: camera\.eye: \[0, -1e\+30, 0\] is beyond' \
  render --scene "$work/far-eye.json" "${small[@]}"
scene farther-eye "{$sphere, \"camera\": {\"eye\": [0, -1e300, 0]}}"
expect_error "an eye at 1e300 blames camera.eye, not up" 20 'farther-eye\.json: camera\.eye: \[0, -1e\+300, 0\] is beyond' \
  render --scene "$work/farther-eye.json" "${small[@]}"
scene tall "{$sphere, \"camera\": {\"projection\": \"orthographic\", \"height\": 1e308}}"
expect_error "an orthographic height of 1e308 blames camera.height" 20 'tall\.json: camera\.height: 1e\+308 is not a finite length' \
  render --scene "$work/tall.json" "${small[@]}"
for height in 1e-300 1e-10; do
  scene "flat$height" "{$sphere, \"camera\": {\"projection\": \"orthographic\", \"height\": $height}}"
  expect_error "an orthographic height of $height (a blank image) is refused" 20 "flat$height\.json: camera\.height: $height" \
    render --scene "$work/flat$height.json" "${small[@]}"
done
scene narrow "{$sphere, \"camera\": {\"fov_y_deg\": 1e-7}}"
expect_error "a field of view finer than float directions is refused" 20 'narrow\.json: camera\.fov_y_deg: 1e-07 degrees' \
  render --scene "$work/narrow.json" "${small[@]}"
for spacing in 1e-300 1e+300; do
  scene "spacing$spacing" "{$sphere, \"spacing\": [$spacing, $spacing, $spacing]}"
  shown="${spacing/+/\\+}"
  expect_error "spacing $spacing blames spacing" 20 "spacing$shown\.json: spacing: \[$shown, $shown, $shown\] makes the volume" \
    render --scene "$work/spacing$spacing.json" "${small[@]}"
done
printf 'NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nspacings: 1e-300 1 1\nencoding: raw\n\nABCDEFGH' >"$work/fine.nrrd"
scene fine '{"volume": {"file": "fine.nrrd"}}'
expect_error "a header's spacing of 1e-300 names the file" 20 'fine\.nrrd: spacing \[1e-300, 1, 1\] makes the volume' \
  render --scene "$work/fine.json" "${small[@]}"
expect_error "--eye-separation 1e300 names the flag" 20 '^strata: --eye-separation: 1e\+300 is not a finite length' \
  render --scene "$work/plain.json" --stereo separate --eye-separation 1e300 --width 8 --height 8 --quiet --out "$work/s.png"

# ---------------------------------------------------------------- flags: NaN, Inf and short messages
for flag in --step --ert-transmittance --convergence --eye-separation; do
  for value in nan inf -inf; do
    expect_error "$flag $value is refused" 10 "^strata: $flag: must be a finite number .*, got $value \(see strata --help\)$" \
      render --stereo separate "$flag" "$value" "${small[@]}"
  done
done
expect_error "a negative --step prints a short range" 10 '^strata: --step: must be a finite number > 0, got -1 \(see strata --help\)$' \
  render --step -1 "${small[@]}"
expect_error "compare --tolerance nan is refused" 10 '^strata: --tolerance: must be a finite number >= 0, got nan' \
  compare "$work/plain.json" "$work/plain.json" --tolerance nan
expect_error "bench sampling-loop --ert-transmittance nan is refused" 10 '--ert-transmittance: must be a finite number' \
  bench sampling-loop --ert-transmittance nan
expect_error "bench sweep --steps nan is refused" 10 '--steps: must be a finite number > 0, got nan' \
  bench sweep --steps 1,nan
expect_error "render --tolerance with --step is refused" 10 '^strata: --step excludes --tolerance' \
  render --tolerance 1e-3 --step 0.1 "${small[@]}"
expect_error "render --tolerance 0 is refused" 10 '^strata: --tolerance: must be a finite number > 0, got 0' \
  render --tolerance 0 "${small[@]}"
expect_error "an unreachable --tolerance is refused, nothing written" 60 \
  '^strata: --tolerance: 1e-12 is not reached on this view: the most accurate setting tried \(step .*\) is estimated at RMSE ' \
  render --tolerance 1e-12 "${small[@]}"
scene tolerance-and-step "{$sphere, \"render\": {\"tolerance\": 1e-3, \"step\": 0.1}}"
expect_error "a scene with render.tolerance and render.step is refused" 10 \
  'tolerance-and-step\.json: render\.tolerance: chooses render\.step itself; give one of the two' \
  render --scene "$work/tolerance-and-step.json" --quiet --out "$work/out.png"
expect_error "an unknown command is named" 10 "^strata: 'frobnicate' is not a command of strata; the commands are render, " frobnicate
expect_error "an unknown bench command is named" 10 "'frobnicate' is not a command of strata bench; the commands are " \
  bench frobnicate

# ---------------------------------------------------------------- JSON that used to pass without a word
scene twice "{$sphere, \"image\": {\"width\": 8, \"height\": 8, \"width\": 9}}"
expect_error "a duplicate scene key is refused" 10 'twice\.json: image\.width: appears twice in one object' \
  render --scene "$work/twice.json" --quiet --out "$work/out.png"
scene twice-deep "{$sphere, \"transfer_function\": {\"points\": [[0, 0, 0, 0, 0], [1, 1, 1, 1, 1]]}, \"camera\": {\"eye\": [0, -3, 0], \"eye\": [0, -4, 0]}}"
expect_error "a duplicate nested scene key is named by its path" 10 'twice-deep\.json: camera\.eye: appears twice' \
  render --scene "$work/twice-deep.json" "${small[@]}"
printf '{"volume": {"generator": "sphere", "dims": [8, 8, 8]}}\0{"volume": 1}' >"$work/nul.json"
expect_error "bytes after a NUL that ends the scene's JSON are refused" 10 'nul\.json: invalid JSON: a NUL byte at byte 54' \
  render --scene "$work/nul.json" "${small[@]}"
scene trailing "{$sphere} {}"
expect_error "a second JSON value after the scene is refused" 10 'trailing\.json: invalid JSON: .*expected end of input' \
  render --scene "$work/trailing.json" "${small[@]}"
printf 'ABCDEFGH' >"$work/dup.raw"
printf '{"dims": [2, 2, 2], "type": "uint8", "type": "uint16"}' >"$work/dup.raw.json"
scene dup-sidecar '{"volume": {"file": "dup.raw"}}'
expect_error "a duplicate sidecar key is refused" 10 'dup\.raw\.json: type: appears twice in one object' \
  render --scene "$work/dup-sidecar.json" "${small[@]}"

# ---------------------------------------------------------------- clipping: render.crop, render.clip, --crop, --clip
expect_error "--crop with five numbers is refused" 10 '^strata: --crop: expected x0,y0,z0,x1,y1,z1, 6 finite numbers, got "1,2,3,4,5"$' \
  render --crop 1,2,3,4,5 "${small[@]}"
expect_error "--crop with a word is refused" 10 '^strata: --crop: expected .* got "0,0,0,1,1,x"$' \
  render --crop 0,0,0,1,1,x "${small[@]}"
expect_error "--crop with inf is refused" 10 '^strata: --crop: expected .* got "0,0,0,1,1,inf"$' \
  render --crop 0,0,0,1,1,inf "${small[@]}"
expect_error "--crop with min above max is refused" 10 '^strata: --crop: min \[0, 0, 5\] is not below max \[1, 1, 1\] in z$' \
  render --crop 0,0,5,1,1,1 "${small[@]}"
expect_error "--crop beyond float coordinates is refused" 10 '^strata: --crop: .* is beyond \+-1e\+18 world units' \
  render --crop 0,0,0,1,1,1e30 "${small[@]}"
expect_error "--clip with three numbers is refused" 10 '^strata: --clip: expected nx,ny,nz,d, 4 finite numbers, got "1,0,0"$' \
  render --clip 1,0,0 "${small[@]}"
expect_error "--clip with nan is refused" 10 '^strata: --clip: expected .* got "nan,0,0,1"$' \
  render --clip nan,0,0,1 "${small[@]}"
expect_error "--clip with a zero normal is refused" 10 "^strata: --clip: plane 0's normal \[0, 0, 0\] is not a finite, non-zero vector$" \
  render --clip 0,0,0,1 "${small[@]}"
expect_error "--clip seven times is refused" 10 '^strata: --clip: 7 planes, at most 6$' \
  render --clip 1,0,0,0 --clip 1,0,0,0 --clip 1,0,0,0 --clip 1,0,0,0 --clip 1,0,0,0 --clip 1,0,0,0 --clip 1,0,0,0 \
  "${small[@]}"
expect_error "--clip offset beyond float coordinates is refused" 10 '^strata: --clip: offset 1e\+30 puts a plane beyond' \
  render --clip 1,0,0,1e30 "${small[@]}"
scene crop-shape "{$sphere, \"render\": {\"crop\": [0, 0, 0, 1, 1, 1]}}"
expect_error "render.crop as an array is refused" 10 'crop-shape\.json: render\.crop: expected an object, got array$' \
  render --scene "$work/crop-shape.json" "${small[@]}"
scene crop-key "{$sphere, \"render\": {\"crop\": {\"min\": [0, 0, 0], \"max\": [1, 1, 1], \"mx\": 1}}}"
expect_error "an unknown key in render.crop is refused" 10 'crop-key\.json: render\.crop\.mx: unknown key$' \
  render --scene "$work/crop-key.json" "${small[@]}"
scene crop-half "{$sphere, \"render\": {\"crop\": {\"min\": [0, 0, 0]}}}"
expect_error "render.crop without max is refused" 10 'crop-half\.json: render\.crop: needs both "min" and "max"$' \
  render --scene "$work/crop-half.json" "${small[@]}"
scene crop-order "{$sphere, \"render\": {\"crop\": {\"min\": [0, 2, 0], \"max\": [1, 1, 1]}}}"
expect_error "render.crop with min above max is refused" 10 'crop-order\.json: render\.crop: min \[0, 2, 0\] is not below max \[1, 1, 1\] in y$' \
  render --scene "$work/crop-order.json" "${small[@]}"
scene clip-shape "{$sphere, \"render\": {\"clip\": {\"normal\": [1, 0, 0], \"offset\": 0}}}"
expect_error "render.clip as one object is refused" 10 'clip-shape\.json: render\.clip: expected an array of planes, got object$' \
  render --scene "$work/clip-shape.json" "${small[@]}"
scene clip-normal "{$sphere, \"render\": {\"clip\": [{\"normal\": [1, 0], \"offset\": 0}]}}"
expect_error "a clip normal of two numbers is refused" 10 'clip-normal\.json: render\.clip\[0\]\.normal: expected \[x, y, z\], three numbers$' \
  render --scene "$work/clip-normal.json" "${small[@]}"
scene clip-offset "{$sphere, \"render\": {\"clip\": [{\"normal\": [1, 0, 0], \"offset\": \"1\"}]}}"
expect_error "a clip offset as a string is refused" 10 'clip-offset\.json: render\.clip\[0\]\.offset: expected a number, got string$' \
  render --scene "$work/clip-offset.json" "${small[@]}"
scene clip-zero "{$sphere, \"render\": {\"clip\": [{\"normal\": [1, 0, 0], \"offset\": 0}, {\"normal\": [0, 0, 0], \"offset\": 1}]}}"
expect_error "a zero clip normal in the scene is refused" 10 "clip-zero\.json: render\.clip: plane 1's normal \[0, 0, 0\] is not a finite, non-zero vector$" \
  render --scene "$work/clip-zero.json" "${small[@]}"
scene clip-many "{$sphere, \"render\": {\"clip\": [$(printf '{"normal": [1, 0, 0], "offset": 0},%.0s' 1 2 3 4 5 6){\"normal\": [1, 0, 0], \"offset\": 0}]}}"
expect_error "seven planes in the scene are refused" 10 'clip-many\.json: render\.clip: 7 planes, at most 6$' \
  render --scene "$work/clip-many.json" "${small[@]}"
check "a crop that removes everything renders a transparent image" \
  timeout 30 "$strata" render --crop 100,100,100,101,101,101 "${small[@]}"
check "--clip takes a negative first number after a space" \
  timeout 30 "$strata" render --clip -1,0,0,0 "${small[@]}"

echo "input_tests: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
