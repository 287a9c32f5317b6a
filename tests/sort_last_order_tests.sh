#!/usr/bin/env bash
# Sort-last with the eye exactly on split planes, end to end: N devices, time partition, stereo and
# MPI ranks (every strategy) must all give the one-device image. The scene is issue 13's repro: the
# default eye (0, -3, 0) lies inside the 16-unit box, on the central x split.
# Usage: sort_last_order_tests.sh path/to/strata path/to/tests
set -uo pipefail
strata="$1"
source "$2/check_helpers.sh"
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_plm_rsh_agent=false
export OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_hwloc_base_binding_policy=none
mpi=(timeout 120 mpirun --allow-run-as-root --oversubscribe)

scene() {  # scene NAME EYE TARGET [TIME_STEP]: blobs 16^3, 24x24, termination off
  echo "{\"volume\": {\"generator\": \"blobs\", \"dims\": [16, 16, 16], \"time_steps\": 4 ${4:+, \"time_step\": $4}},
    \"transfer_function\": {\"points\": [[0, 0, 0, 0, 0], [1, 1, 0.8, 0.5, 2]]},
    \"camera\": {\"eye\": $2, \"target\": $3, \"up\": [0, 0, 1], \"fov_y_deg\": 90},
    \"image\": {\"width\": 24, \"height\": 24}, \"render\": {\"ert_transmittance\": 0}}" >"$work/$1.json"
}
scene plane '[0, -3, 0]' '[0, 0, 0]' 3          # on the x split (the issue's case)
scene edge '[0, -3, 0]' '[-1, 0, 0.5]' 3        # the same eye looking across the plane
scene centre '[0, 0, 0]' '[1, 2, 0.5]' 3        # on every central plane at once (kd corner)
scene face '[0, -8, 0]' '[0.5, 0, 0.2]' 3       # on the volume's outer face and the x split
scene steps '[0, 0, 0]' '[1, 2, 0.5]'           # all four time steps

same() {  # same NAME A B: the images agree to compositing rounding
  check "$1" "$strata" compare "$2" "$3" --tolerance 1e-5
}

for s in plane edge centre face; do
  check "$s: one device" "$strata" render --scene "$work/$s.json" --quiet --out "$work/${s}_1.exr"
  for n in 2 3 4 5 6 7 8; do
    check "$s: $n devices" "$strata" render --scene "$work/$s.json" --quiet --devices "$n" --out "$work/${s}_$n.exr"
    same "EyeOnASplitPlane: $s, $n devices equal one" "$work/${s}_1.exr" "$work/${s}_$n.exr"
  done
  check "$s: 3 devices, 3 bricks each" "$strata" render --scene "$work/$s.json" --quiet --devices 3 \
    --bricks-per-device 3 --out "$work/${s}_9.exr"
  same "EyeOnASplitPlane: $s, 9 bricks equal one" "$work/${s}_1.exr" "$work/${s}_9.exr"
done

# Stereo: each eye has its own order. Looking along +y moves the eyes along x exactly, so the left eye
# of a pair centred at x = 0.25 with separation 0.5 sits on the x split.
scene stereo '[0.25, -3, 0]' '[0.25, 0, 0]' 3
stereo=(--stereo separate --eye-separation 0.5)
check "stereo: one device" "$strata" render --scene "$work/stereo.json" --quiet "${stereo[@]}" --out "$work/st_1.exr"
for n in 2 4 7; do
  check "stereo: $n devices" "$strata" render --scene "$work/stereo.json" --quiet "${stereo[@]}" --devices "$n" \
    --out "$work/st_$n.exr"
  for eye in left right; do
    same "EyeOnASplitPlane: stereo $eye eye, $n devices equal one" "$work/st_1_$eye.exr" "$work/st_${n}_$eye.exr"
  done
done

# Time-varying: every step, bricks across devices and whole steps per device.
check "steps: one device" "$strata" render --scene "$work/steps.json" --quiet --frames all --out "$work/s1_%d.exr"
for args in "--devices 5" "--devices 3 --partition time"; do
  tag=$(echo "$args" | tr -dc 'a-z0-9')
  check "steps: $args" "$strata" render --scene "$work/steps.json" --quiet --frames all $args \
    --out "$work/s${tag}_%d.exr"
  for t in 0 1 2 3; do same "EyeOnASplitPlane: time step $t, $args" "$work/s1_$t.exr" "$work/s${tag}_$t.exr"; done
done

# MPI ranks, every strategy.
for case in "plane 2" "plane 3" "plane 4" "centre 4"; do
  read -r s r <<<"$case"
  for strategy in direct binary-swap radix-k tree; do
    out="$work/${s}_mpi_${r}_$strategy.exr"
    check "$s: $r ranks, $strategy" "${mpi[@]}" -np "$r" "$strata" render --mpi --scene "$work/$s.json" --quiet \
      --composite "$strategy" --out "$out"
    same "EyeOnASplitPlane: $s, $r ranks, $strategy equal one device" "$work/${s}_1.exr" "$out"
  done
done

echo "$passes passed, $failures failed"
[ "$failures" -eq 0 ]
