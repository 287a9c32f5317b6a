#!/usr/bin/env bash
# strata render --mpi when something fails on some ranks only, or the ranks disagree: every rank ends
# promptly and with the same exit code (2 for bad input), and rank 0 prints the failing rank's one
# line once. Every run has a 60 s bound, so a hang fails a check instead of hanging CI. Per-rank
# inputs come from Open MPI's MPMD syntax (-np 1 -wdir A strata ... : -np 1 -wdir B strata ...) and
# `env`. Small on purpose: 16^3 volumes, 8x8 images, 2 or 3 ranks.
# Usage: mpi_failure_tests.sh path/to/strata path/to/tests
set -uo pipefail
strata=$(realpath "$1")  # the ranks run in folders of their own
source "$2/check_helpers.sh"
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_plm_rsh_agent=false
export OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_hwloc_base_binding_policy=none
mpi=(timeout 60 mpirun --allow-run-as-root --oversubscribe)
# Each rank runs as `ranked strata ...`, which leaves its exit code in $work/code.RANK.
export RANK_CODES="$work/code"
ranked=(sh -c '"$0" "$@"; code=$?; echo $code >"$RANK_CODES.$OMPI_COMM_WORLD_RANK"; exit $code')

# expect_agreed NAME RANKS CODE PATTERN COMMAND...: each of RANKS ranks exits CODE by itself within
# the bound, and stderr holds one strata line (mpirun's own lines aside), matching PATTERN. mpirun
# is told not to end the other ranks when one exits non-zero (its default, which would hide whether
# they stop by themselves); it then exits 0 itself, and by default with the first rank's code.
expect_agreed() {
  local name="$1" ranks="$2" code="$3" pattern="$4"; shift 4
  rm -f "$RANK_CODES".*
  export OMPI_MCA_orte_abort_on_non_zero_status=0
  "$@" >"$work/out" 2>"$work/err"
  local got=$? r fine=1
  unset OMPI_MCA_orte_abort_on_non_zero_status
  for ((r = 0; r < ranks; r++)); do [ "$(cat "$RANK_CODES.$r" 2>/dev/null)" = "$code" ] || fine=0; done
  [ "$got" -ne 124 ] && [ "$(grep -c '^strata:' "$work/err")" -eq 1 ] || fine=0
  grep '^strata:' "$work/err" | grep -qE -e "$pattern" || fine=0
  if [ "$fine" -eq 1 ]; then passes=$((passes + 1)); else
    failures=$((failures + 1)); echo "FAIL: $name (exit $got, wanted $code from $ranks ranks; ranks:" \
      "$(cat "$RANK_CODES".* 2>/dev/null | tr '\n' ' '); stderr:)"; cat "$work/err"; fi
}

# scene VOLUME [MORE]: a scene of VOLUME (JSON), 8x8, the eye off every split plane.
scene() {
  echo "{\"volume\": $1, \"transfer_function\": {\"points\": [[0, 0, 0, 0, 0], [1, 1, 0.8, 0.5, 0.2]]},
    \"camera\": {\"eye\": [30, -40, 20], \"target\": [0, 0, 0], \"up\": [0, 0, 1], \"fov_y_deg\": 30},
    \"image\": {\"width\": 8, \"height\": 8}, \"render\": {\"ert_transmittance\": 0}${2:-}}"
}
sphere='{"generator": "sphere", "dims": [16, 16, 16]}'
raw='{"file": "vol.raw", "dims": [16, 16, 16], "type": "uint8"}'
head -c 4096 /dev/urandom >"$work/noise.raw"
for r in 0 1; do mkdir -p "$work/r$r"; scene "$sphere" >"$work/r$r/sphere.json"; scene "$raw" >"$work/r$r/raw.json"; done
cp "$work/noise.raw" "$work/r0/vol.raw"
two_ranks() {  # two_ranks "RANK 0 ARGS" "RANK 1 ARGS": strata render --mpi in $work/r0 and $work/r1
  "${mpi[@]}" -np 1 -wdir "$work/r0" "${ranked[@]}" "$strata" render --mpi --quiet $1 \
    : -np 1 -wdir "$work/r1" "${ranked[@]}" "$strata" render --mpi --quiet $2
}

# AVolumeMissingOnOneRank: the volume file is in rank 0's folder only (a node without the share).
expect_agreed "AVolumeMissingOnOneRank" 2 2 'rank 1: .*vol\.raw' \
  two_ranks "--scene raw.json --out o.exr" "--scene raw.json --out o.exr"
check "AVolumeMissingOnOneRank: nothing written" test ! -e "$work/r0/o.exr"
two_ranks "--scene raw.json" "--scene raw.json" >"$work/out" 2>&1
check "AVolumeMissingOnOneRank: mpirun exits 2 as it is by default" test $? -eq 2
# AnUnknownSceneKeyOnOneRank
scene "$sphere" ', "bogus": 1' >"$work/r1/bogus.json"
cp "$work/r0/sphere.json" "$work/r0/bogus.json"
expect_agreed "AnUnknownSceneKeyOnOneRank" 2 2 'rank 1: .*bogus' \
  two_ranks "--scene bogus.json --out o.exr" "--scene bogus.json --out o.exr"
# ABadSceneOnEveryRankSaysItOnce: the same failure everywhere reads as in one process.
expect_agreed "ABadSceneOnEveryRankSaysItOnce" 3 2 '^strata: [^ ]*bogus.json: bogus' \
  "${mpi[@]}" -np 3 "${ranked[@]}" "$strata" render --mpi --quiet --scene "$work/r1/bogus.json"
# AMalformedFaultOnOneRank
expect_agreed "AMalformedFaultOnOneRank" 2 2 'rank 1: STRATA_FAULT' \
  "${mpi[@]}" -np 1 "${ranked[@]}" "$strata" render --mpi --quiet --scene "$work/r0/sphere.json" \
  : -np 1 env STRATA_FAULT=bogus "${ranked[@]}" "$strata" render --mpi --quiet --scene "$work/r0/sphere.json"
# AFlagRefusedOnOneRankBeforeMpiStarts: refused while parsing, before MPI_Init; mpirun ends the job.
"${mpi[@]}" -np 1 "$strata" render --mpi --quiet --scene "$work/r0/sphere.json" \
  : -np 1 "$strata" render --mpi --quiet --scene "$work/r0/sphere.json" --width 0 >"$work/out" 2>"$work/err"
check "AFlagRefusedOnOneRankBeforeMpiStarts: exit 2" test $? -eq 2

# Outputs: rank 0 alone checks and writes them.
touch "$work/r0/file"
expect_agreed "AnUnwritableOutOnRankZero" 2 2 'rank 0: --out file/o\.exr' \
  two_ranks "--scene sphere.json --out file/o.exr" "--scene sphere.json --out file/o.exr"
mkdir -p "$work/r0/folder.exr"
"$strata" render --quiet --scene "$work/r0/sphere.json" --out "$work/r0/folder.exr" 2>/dev/null
one_process=$?
expect_agreed "AnOutputThatFailsToWriteOnRankZero" 2 "$one_process" 'rank 0: .*folder\.exr' \
  two_ranks "--scene sphere.json --out folder.exr" "--scene sphere.json --out folder.exr"
check "AnOutputThatFailsToWriteOnRankZero: exits as one process does, non-zero" test "$one_process" -ne 0
touch "$work/r1/file"
check "AnUnwritableOutOnRankOneAlone: rank 1 ignores it" \
  two_ranks "--scene sphere.json --out out/o.exr" "--scene sphere.json --out file/o.exr"
check "AnUnwritableOutOnRankOneAlone: rank 0 wrote" test -s "$work/r0/out/o.exr"
# OnlyRankZeroTouchesOutputs: the others create no --out or --stats folder in their own directories.
check "OnlyRankZeroTouchesOutputs" two_ranks "--scene sphere.json --out o1/a.exr --stats a.json" \
  "--scene sphere.json --out o1/a.exr --stats a.json"
check "OnlyRankZeroTouchesOutputs: rank 0 wrote" test -s "$work/r0/o1/a.exr" -a -s "$work/r0/a.json"
check "OnlyRankZeroTouchesOutputs: rank 1 made nothing" test ! -e "$work/r1/o1" -a ! -e "$work/r1/a.json"

# RanksThatDisagree: each setting that differs is named, with both values, and refused.
cp "$work/noise.raw" "$work/r1/vol.raw"
disagree() {  # disagree NAME PATTERN "RANK 1 ARGS": rank 0 runs the raw scene as it is
  expect_agreed "RanksThatDisagree: $1" 2 2 "rank 1: $2" two_ranks "--scene raw.json --out o.exr" "--out o.exr $3"
}
disagree "--step" 'render\.step is 0\.02 here but 0\.5 on rank 0' "--scene raw.json --step 0.02"
disagree "--width" 'image\.width is 9 here but 8 on rank 0' "--scene raw.json --width 9"
disagree "--composite" '--composite is tree here but auto on rank 0' "--scene raw.json --composite tree"
scene "$raw" ', "lighting": {"ambient": 0.25}' >"$work/r1/lit.json"
disagree "lighting" 'render\.shading is true' "--scene lit.json"
head -c 4096 /dev/urandom >"$work/r1/other.raw"
scene '{"file": "other.raw", "dims": [16, 16, 16], "type": "uint8"}' >"$work/r1/same.json"
check "RanksThatDisagree: another file of the same shape is not a setting" \
  two_ranks "--scene raw.json --out o.exr" "--scene same.json --out o.exr"
echo '{"dims": [16, 16, 16], "type": "uint8", "spacing": [1, 1, 2]}' >"$work/r1/vol.raw.json"
scene '{"file": "vol.raw"}' >"$work/r1/sidecar.json"
echo '{"dims": [16, 16, 16], "type": "uint8", "spacing": [1, 1, 1]}' >"$work/r0/vol.raw.json"
cp "$work/r1/sidecar.json" "$work/r0/sidecar.json"
expect_agreed "RanksThatDisagree: the volume's spacing" 2 2 'rank 1: volume spacing is \[1, 1, 2\] here but \[1, 1, 1\]' \
  two_ranks "--scene sidecar.json --out o.exr" "--scene sidecar.json --out o.exr"
rm "$work/r0/vol.raw.json" "$work/r1/vol.raw.json"

# AFilesSceneOfOneStep: a "files" pattern that resolves to one step renders as one process does.
mkdir -p "$work/steps"
for t in 5 6 7; do head -c 4096 /dev/urandom >"$work/steps/t00$t.raw"; done
files='"files": "steps/t%03d.raw", "dims": [16, 16, 16], "type": "uint8"'
scene "{$files, \"time_steps\": [6, 6]}" >"$work/one_step.json"
scene "{$files, \"time_steps\": [5, 7], \"time_step\": 1}" >"$work/chosen_step.json"
for s in one_step chosen_step; do
  check "AFilesSceneOfOneStep: $s, one process" "$strata" render --quiet --scene "$work/$s.json" --out "$work/${s}_1.exr"
  check "AFilesSceneOfOneStep: $s, 2 ranks" "${mpi[@]}" -np 2 "$strata" render --mpi --quiet \
    --scene "$work/$s.json" --out "$work/${s}_2.exr"
  check "AFilesSceneOfOneStep: $s, 2 ranks equal one process" "$strata" compare "$work/${s}_1.exr" "$work/${s}_2.exr" \
    --tolerance 1e-5
done

# Time-varying volumes: a bad step inside one rank's range (--partition time: rank 1 owns steps 1
# and 2), and a bad step on one rank's node only (--partition bricks: every rank reads every step).
nan_steps() {  # nan_steps FOLDER: float32 steps 0..2 of 16^3 values 0.5, step 2 with a NaN voxel
  mkdir -p "$1"
  for t in 0 1 2; do
    LC_ALL=C awk -v bad="$t" 'BEGIN { for (i = 0; i < 4096; i++)
      if (bad == 2 && i == 3000) printf "%c%c%c%c", 0, 0, 192, 127; else printf "%c%c%c%c", 0, 0, 0, 63 }' \
      >"$1/s$t.raw"
  done
}
nan_steps "$work/r0/nan"
mkdir -p "$work/r1/nan"
for t in 0 1 2; do cp "$work/r0/nan/s$t.raw" "$work/r1/nan/"; done
LC_ALL=C awk 'BEGIN { for (i = 0; i < 4096; i++) printf "%c%c%c%c", 0, 0, 0, 63 }' >"$work/r0/nan/s2.raw"
steps_scene='{"files": "nan/s%d.raw", "time_steps": [0, 2], "dims": [16, 16, 16], "type": "float32", "range": [0, 1]}'
for r in 0 1; do scene "$steps_scene" >"$work/r$r/steps.json"; done
expect_agreed "ABadTimeStepInOneRanksRange" 2 2 'rank 1: .*s2\.raw.*NaN' \
  two_ranks "--scene steps.json --frames all --partition time --out f/%d.exr" \
  "--scene steps.json --frames all --partition time --out f/%d.exr"
expect_agreed "ABadTimeStepOnOneRanksNode" 2 2 'rank 1: .*s2\.raw.*NaN' \
  two_ranks "--scene steps.json --frames all --out g/%d.exr" "--scene steps.json --frames all --out g/%d.exr"

# AFrameThatFailsToWriteOnRankZero: frame 1's file is a folder; rank 0 finds out while the others
# render on, and the next frame's agreement stops them, with the exit code of one process.
mkdir -p "$work/r0/w/1.exr"
"$strata" render --quiet --scene "$work/r0/steps.json" --frames all --out "$work/r0/w/%d.exr" 2>/dev/null
one_process=$?
for partition in bricks time; do
  expect_agreed "AFrameThatFailsToWriteOnRankZero, --partition $partition" 2 "$one_process" 'rank 0: .*w/1\.exr' \
    "${mpi[@]}" -np 2 -wdir "$work/r0" "${ranked[@]}" "$strata" render --mpi --quiet --scene steps.json --frames all \
    --partition "$partition" --out "w/%d.exr"
done
check "AFrameThatFailsToWriteOnRankZero: one process fails too" test "$one_process" -ne 0

# DeviceFaultsOfEveryRankInRankZerosStats: a device lost on rank 1 only.
for args in "" "--scene steps.json --frames all --partition time"; do
  check "DeviceFaultsOfEveryRankInRankZerosStats ${args:-static}" \
    "${mpi[@]}" -np 1 -wdir "$work/r0" "$strata" render --mpi --quiet --devices 2 ${args:---scene sphere.json} \
    --stats "$work/faults.json" : -np 1 -wdir "$work/r0" env STRATA_FAULT=device-lost:1 "$strata" render --mpi \
    --quiet --devices 2 ${args:---scene sphere.json}
  check "DeviceFaultsOfEveryRankInRankZerosStats ${args:-static}: devices_lost" \
    grep -q '"devices_lost": 1' "$work/faults.json"
  check "DeviceFaultsOfEveryRankInRankZerosStats ${args:-static}: the event names the rank" \
    grep -q '"rank 1: device 1 dropped' "$work/faults.json"
done

echo "mpi failures: $passes passed, $failures failed"
[ "$failures" -eq 0 ]
