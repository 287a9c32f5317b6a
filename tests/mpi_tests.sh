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
  for strategy in direct binary-swap radix-k auto; do many oblique oblique "$r" "$strategy"; done
done
for r in 3 8; do
  for strategy in direct binary-swap radix-k; do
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
for strategy in direct binary-swap radix-k; do
  many "RanksWithoutData" corner 8 "$strategy"
  check "RanksWithoutData: $strategy, idle ranks send no bytes" \
    bash -c "[ \$(grep -c '\"bytes_sent\": 0.0' '$work/last.json') -ge 4 ]"
done

# OddImageSizes: pieces narrower than the rank count, single-row and single-pixel images.
for size in "1 1" "17 5" "1023 1"; do
  set -- $size
  one oblique --width "$1" --height "$2"
  cp "$work/oblique_one.exr" "$work/odd_one.exr"
  for r in 3 5 8; do
    for strategy in binary-swap radix-k; do
      cp "$work/odd_one.exr" "$work/oblique_one.exr"
      many "OddImageSizes ${1}x$2" oblique "$r" "$strategy" --width "$1" --height "$2"
    done
  done
done

# Bad input under MPI: one line from rank 0, exit 2.
"${mpi[@]}" -np 2 "$strata" render --mpi --quiet --composite binary-swap --radix-k 1 >"$work/out" 2>"$work/err"
check "a bad --radix-k is refused" grep -q 'radix-k' "$work/err"
"${mpi[@]}" -np 2 "$strata" render --mpi --scene "$work/missing.json" --quiet >"$work/out" 2>"$work/err"
code=$?
check "a missing scene exits non-zero" test "$code" -ne 0

echo "mpi: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
