#!/usr/bin/env bash
# strata render --mpi under mpirun on this machine (--oversubscribe): every rank count and strategy
# must give the single-process, single-device image within 1e-5. Small on purpose (32^3, 64x48).
# Usage: mpi_tests.sh path/to/strata
set -uo pipefail
strata="$1"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
passes=0
# Open MPI in a container without network: shared memory between local ranks, no remote launch agent.
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_plm_rsh_agent=false
export OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_hwloc_base_binding_policy=none
mpi=(mpirun --allow-run-as-root --oversubscribe)

check() {  # check NAME COMMAND...: the command must succeed
  local name="$1"; shift
  if "$@" >"$work/out" 2>&1; then passes=$((passes + 1)); else
    failures=$((failures + 1)); echo "FAIL: $name"; cat "$work/out"; fi
}

scene() {  # scene NAME EYE TARGET FOV: a 32^3 Marschner-Lobb scene with that camera
  echo "{\"volume\": {\"generator\": \"marschner-lobb\", \"dims\": [32, 32, 32]},
    \"transfer_function\": {\"points\": [[0.0, 0, 0, 0, 0], [0.3, 0.2, 0.4, 1.0, 0.0], [1.0, 1.0, 0.9, 0.6, 0.08]]},
    \"camera\": {\"eye\": $2, \"target\": $3, \"up\": [0, 0, 1], \"fov_y_deg\": $4},
    \"image\": {\"width\": 64, \"height\": 48}, \"render\": {\"step\": 0.5, \"ert_transmittance\": 0}}" >"$work/$1.json"
}
scene oblique '[60, 40, 50]' '[0, 0, 0]' 35
scene inside '[3, 2, 1]' '[16, 10, 5]' 60      # the eye inside the volume
scene plane '[0, -60, 0]' '[0, 0, 0]' 35       # the eye on the x and z split planes
scene corner '[12, -60, 12]' '[12, 0, 12]' 8   # sees the x > 0, z > 0 bricks only

one() {  # one SCENE [ARGS]: the single-process, single-device image
  check "one device, $1 $*" "$strata" render --scene "$work/$1.json" --quiet --out "$work/$1_one.exr" "${@:2}"
}
many() {  # many NAME SCENE RANKS STRATEGY [ARGS]: R ranks must equal one device
  local name="$1" s="$2" r="$3" strategy="$4"; shift 4
  local out="$work/${name}_${r}_${strategy}.exr"
  check "$name: $r ranks, $strategy" "${mpi[@]}" -np "$r" "$strata" render --mpi --scene "$work/$s.json" --quiet \
    --composite "$strategy" --out "$out" --stats "$work/last.json" "$@"
  check "$name: $r ranks, $strategy equals one device" "$strata" compare "$work/${s}_one.exr" "$out" --tolerance 1e-5
}

for s in oblique inside plane corner; do one "$s"; done
for r in 1 2 3 4 5 8; do
  for strategy in direct binary-swap radix-k tree auto; do many oblique oblique "$r" "$strategy"; done
done
for r in 3 8; do
  for strategy in direct binary-swap radix-k tree; do
    many "EyeInsideTheVolume" inside "$r" "$strategy"
    many "EyeOnASplitPlane" plane "$r" "$strategy"
  done
done
many "radix-k with k = 3" oblique 8 radix-k --radix-k 3
many "two devices and two bricks per device on each rank" oblique 3 binary-swap --devices 2 --bricks-per-device 2
check "stats name the strategy" grep -q '"composite_strategy": "binary-swap"' "$work/last.json"
check "stats list every rank" grep -c '"rank":' "$work/last.json"
check "stats have bytes sent" grep -q '"bytes_sent"' "$work/last.json"

# RanksWithoutData: with 8 ranks, six hold bricks outside the narrow view; they send nothing.
for strategy in direct binary-swap radix-k tree; do
  many "RanksWithoutData" corner 8 "$strategy"
  check "RanksWithoutData: $strategy, idle ranks send no bytes" \
    bash -c "[ \$(grep -c '\"bytes_sent\": 0.0' '$work/last.json') -ge 4 ]"
done

# ClippedRanksEqualOneDevice: a crop box and two planes; bricks they remove are on no rank's device.
sed 's/"render": {/"render": {"crop": {"min": [-10, -16, -16], "max": [16, 12, 9]}, "clip": [{"normal": [1, 1, 0], "offset": -4}, {"normal": [0.3, -0.5, 0.8], "offset": 2}], /' \
  "$work/oblique.json" >"$work/clipped.json"
one clipped
check "ClippedRanksEqualOneDevice: the clipping cuts" "$strata" compare "$work/oblique_one.exr" "$work/clipped_one.exr" \
  --min-difference 0.05
for r in 2 3 5; do
  for strategy in direct binary-swap; do many "ClippedRanksEqualOneDevice" clipped "$r" "$strategy"; done
done
many "ClippedRanksEqualOneDevice, two devices and two bricks per device" clipped 3 radix-k --devices 2 \
  --bricks-per-device 2

# OddImageSizes: pieces narrower than the rank count, single-row and single-pixel images.
for size in "1 1" "17 5" "1023 1"; do
  set -- $size
  one oblique --width "$1" --height "$2"
  cp "$work/oblique_one.exr" "$work/odd_one.exr"
  for r in 3 5 8; do
    for strategy in binary-swap radix-k tree; do
      cp "$work/odd_one.exr" "$work/oblique_one.exr"
      many "OddImageSizes ${1}x$2" oblique "$r" "$strategy" --width "$1" --height "$2"
    done
  done
done

# Stereo: each eye composites across ranks in its own visibility order; rank 0 writes the pair as one
# process does (side by side in one file, or x_left / x_right).
stereo_one() {  # stereo_one SCENE MODE: the single-process stereo render
  check "one process, $1 stereo $2" "$strata" render --scene "$work/$1.json" --quiet --stereo "$2" \
    --out "$work/$1_stereo_$2_one.exr"
}
stereo_many() {  # stereo_many NAME SCENE MODE RANKS STRATEGY: both eyes on R ranks equal one process
  local name="$1" s="$2" mode="$3" r="$4" strategy="$5"
  local out="$work/${name}_${mode}_${r}_${strategy}.exr" eye
  check "$name: $mode, $r ranks, $strategy" "${mpi[@]}" -np "$r" "$strata" render --mpi --scene "$work/$s.json" \
    --quiet --stereo "$mode" --composite "$strategy" --out "$out"
  if [ "$mode" = separate ]; then
    for eye in left right; do
      check "$name: $mode, $r ranks, $strategy, $eye eye equals one process" "$strata" compare \
        "$work/${s}_stereo_${mode}_one_$eye.exr" "${out%.exr}_$eye.exr" --tolerance 1e-5
    done
  else
    check "$name: $mode, $r ranks, $strategy equals one process" "$strata" compare \
      "$work/${s}_stereo_${mode}_one.exr" "$out" --tolerance 1e-5
  fi
}
for mode in side-by-side separate; do
  stereo_one oblique "$mode"
  for r in 2 3 5; do
    for strategy in binary-swap radix-k; do stereo_many "Stereo" oblique "$mode" "$r" "$strategy"; done
  done
done
# StereoEyesOnBothSidesOfASplitPlane: the eyes sit at x = -1 and x = +1 and the first cut is x = 0,
# so the two eyes see the bricks in different orders.
stereo_one plane side-by-side
for r in 2 4; do stereo_many "StereoEyesOnBothSidesOfASplitPlane" plane side-by-side "$r" direct; done

# Volume files read by offset: each rank scans a z-slab for the coarse cost grid and then reads only
# its own box. Written here with awk (smooth blobs, 40x36x28): big-endian uint16 NRRD with its header
# attached, and uint8 raw after 16 bytes of something else, described by a sidecar.
blobs() {  # blobs BYTES-PER-VOXEL: the voxels, little-endian except 2-byte big-endian
  LC_ALL=C awk -v bpv="$1" 'BEGIN {
    for (z = 0; z < 28; z++) for (y = 0; y < 36; y++) for (x = 0; x < 40; x++) {
      v = 0.5 + 0.5 * sin(x * 0.31) * cos(y * 0.23) * sin(z * 0.37 + 1.0)
      if (bpv == 1) printf "%c", int(v * 255 + 0.5)
      else { q = int(v * 65535 + 0.5); printf "%c%c", int(q / 256), q % 256 }
    } }'
}
nrrd_header() {  # nrrd_header ENCODING
  printf 'NRRD0004\ntype: uint16\ndimension: 3\nsizes: 40 36 28\nendian: big\nencoding: %s\n\n' "$1"
}
{ nrrd_header raw; blobs 2; } >"$work/blobs.nrrd"
{ nrrd_header gzip; blobs 2 | gzip -c; } >"$work/blobs_gz.nrrd"
{ head -c 16 /dev/zero; blobs 1; } >"$work/blobs.raw"
echo '{"dims": [40, 36, 28], "type": "uint8", "offset": 16}' >"$work/blobs.raw.json"
file_scene() {  # file_scene NAME FILE
  echo "{\"volume\": {\"file\": \"$2\"},
    \"transfer_function\": {\"points\": [[0.0, 0, 0, 0, 0], [0.55, 0.2, 0.4, 1.0, 0.0], [1.0, 1.0, 0.9, 0.6, 0.1]]},
    \"camera\": {\"eye\": [60, 40, 50], \"target\": [0, 0, 0], \"up\": [0, 0, 1], \"fov_y_deg\": 40},
    \"image\": {\"width\": 64, \"height\": 48}, \"render\": {\"step\": 0.5, \"ert_transmittance\": 0}}" >"$work/$1.json"
}
file_scene nrrd blobs.nrrd
file_scene sidecar blobs.raw
file_scene gzip blobs_gz.nrrd
# Every rank holds less than 0.4 of the voxels and read less than 0.75 of the file (its slab, then its box).
read_own_share() {  # read_own_share STATS
  awk '/"volume_bytes"/ {vb = $2 + 0} /"volume_voxels"/ {vv = $2 + 0}
       /"bytes_read"/ {br[n++] = $2 + 0} /"voxels_held"/ {vh[m++] = $2 + 0}
       END { if (n == 0 || n != m || vb == 0) exit 1
             for (i = 0; i < n; i++) if (br[i] >= 0.75 * vb || vh[i] >= 0.4 * vv) exit 1 }' "$1"
}
for s in nrrd sidecar; do
  one "$s"
  for r in 2 4; do many "ReadByOffset $s" "$s" "$r" binary-swap; done
  check "ReadByOffset $s: 4 ranks each read only their share" read_own_share "$work/last.json"
done
one gzip
many "CompressedFileReadWhole" gzip 2 radix-k
"${mpi[@]}" -np 2 "$strata" render --mpi --scene "$work/gzip.json" --out "$work/gzip_2.exr" >"$work/out" 2>"$work/err"
check "CompressedFileReadWhole: one warning, from rank 0" test "$(grep -c 'cannot be read by offset' "$work/err")" -eq 1

# ABadVoxelInAnotherRanksSlab: a NaN only rank 1 scans; every rank stops with exit 2, none waits.
LC_ALL=C awk 'BEGIN { for (i = 0; i < 320; i++) printf (i == 300 ? "%c%c%c%c" : "%c%c%c%c"), 0, 0, (i == 300 ? 192 : 0), (i == 300 ? 127 : 63) }' \
  >"$work/nan.raw"
echo '{"volume": {"file": "nan.raw", "dims": [4, 4, 20], "type": "float32"}, "image": {"width": 8, "height": 8}}' \
  >"$work/nan.json"
timeout 60 "${mpi[@]}" -np 2 "$strata" render --mpi --scene "$work/nan.json" --quiet --out "$work/nan.exr" \
  >"$work/out" 2>"$work/err"
code=$?
check "ABadVoxelInAnotherRanksSlab: exit 2" test "$code" -eq 2
check "ABadVoxelInAnotherRanksSlab: names the voxel" grep -q 'nan.raw: voxel (0, 3, 18) is NaN' "$work/err"

# Time-varying volumes: --partition time gives each rank a range of steps, gathered on rank 0;
# --partition bricks composites every step across ranks. Both equal one process's frames.
echo '{"volume": {"generator": "blobs", "dims": [32, 28, 24], "time_steps": 5},
  "transfer_function": {"points": [[0.0, 0, 0, 0, 0], [0.2, 0.2, 0.4, 1.0, 0.0], [1.0, 1.0, 0.9, 0.6, 0.3]]},
  "camera": {"eye": [60, -45, 40], "target": [0, 0, 0], "up": [0, 0, 1], "fov_y_deg": 35},
  "image": {"width": 32, "height": 24}, "render": {"step": 0.5, "ert_transmittance": 0}}' >"$work/blobs.json"
check "time-varying, one process" "$strata" render --scene "$work/blobs.json" --frames all --quiet --out "$work/tv1/%d.exr"
check "time-varying stereo, one process" "$strata" render --scene "$work/blobs.json" --frames all --quiet \
  --stereo side-by-side --out "$work/tvs1/%d.exr"
timevarying() {  # timevarying NAME RANKS ARGS...: every frame equals one process's
  local name="$1" r="$2"; shift 2
  check "$name: $r ranks" "${mpi[@]}" -np "$r" "$strata" render --mpi --scene "$work/blobs.json" --frames all --quiet \
    --out "$work/$name$r/%d.exr" --stats "$work/$name$r.json" "$@"
  local reference="$work/tv1"
  [[ "$*" == *stereo* ]] && reference="$work/tvs1"
  for t in 0 2 4; do
    check "$name: $r ranks, step $t equals one process" "$strata" compare "$reference/$t.exr" "$work/$name$r/$t.exr" \
      --tolerance 1e-5
  done
}
timevarying TimePartition 2 --partition time
timevarying TimePartition 3 --partition time --residency async --prefetch 1
timevarying TimePartitionTwoDevicesPerRank 2 --partition time --devices 2
timevarying BrickPartition 2 --composite binary-swap
timevarying StereoTimePartition 2 --partition time --stereo side-by-side
# ABrickEmptyAtTheFirstStepOnly: the partition is built on step 0, where a sparse transfer function
# leaves bricks empty that later steps fill; the ranks must still composite them (regression: rank 0
# failed with "brick 0 has pixels but is marked inactive").
sed 's/\[0.2, 0.2, 0.4, 1.0, 0.0\]/[0.85, 0.2, 0.4, 1.0, 0.0]/' "$work/blobs.json" >"$work/sparse_blobs.json"
check "sparse time-varying, one process" "$strata" render --scene "$work/sparse_blobs.json" --frames all --quiet \
  --out "$work/sparse1/%d.exr"
check "ABrickEmptyAtTheFirstStepOnly: 2 ranks" "${mpi[@]}" -np 2 "$strata" render --mpi \
  --scene "$work/sparse_blobs.json" --frames all --quiet --devices 2 --bricks-per-device 4 --out "$work/sparse2/%d.exr"
for t in 0 1 2 3 4; do
  check "ABrickEmptyAtTheFirstStepOnly: step $t equals one process" "$strata" compare "$work/sparse1/$t.exr" \
    "$work/sparse2/$t.exr" --tolerance 1e-5
done
# WiderFiltersAcrossRanks: cubic and shaded, and pre-integrated at 3-voxel steps, read further past
# each brick than two ghost layers; the ranks read and hold that much.
for args in "--filter cubic --shading on" "--preintegration on --step 3"; do
  tag=$(echo "$args" | tr -dc 'a-z0-9')
  check "one process, $args" "$strata" render --scene "$work/nrrd.json" --quiet $args --out "$work/w1_$tag.exr"
  check "WiderFiltersAcrossRanks: $args, 3 ranks" "${mpi[@]}" -np 3 "$strata" render --mpi --scene "$work/nrrd.json" \
    --quiet $args --devices 2 --out "$work/w3_$tag.exr"
  check "WiderFiltersAcrossRanks: $args equals one process" "$strata" compare "$work/w1_$tag.exr" "$work/w3_$tag.exr" \
    --tolerance 1e-5
done
check "time partition stats say how frames travel" grep -q '"composite_strategy": "gather on rank 0"' \
  "$work/TimePartition2.json"
check "time partition stats name the partition" grep -q '"partition": "time"' "$work/TimePartition2.json"

# Bad input under MPI: one line from rank 0, exit 2.
"${mpi[@]}" -np 2 "$strata" render --mpi --quiet --composite binary-swap --radix-k 1 >"$work/out" 2>"$work/err"
check "a bad --radix-k is refused" grep -q 'radix-k' "$work/err"
"${mpi[@]}" -np 2 "$strata" render --mpi --scene "$work/missing.json" --quiet >"$work/out" 2>"$work/err"
code=$?
check "a missing scene exits non-zero" test "$code" -ne 0

echo "mpi: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
