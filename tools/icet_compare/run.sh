#!/usr/bin/env bash
# Runs strata_icet_compare for each rank count on this machine; exits non-zero if any run does
# (images that differ beyond the tolerance, or a failure).
# Usage: tools/icet_compare/run.sh build/strata_icet_compare [RANKS...] [-- HARNESS ARGS]
set -uo pipefail
harness="$1"; shift
ranks=()
while [ $# -gt 0 ] && [ "$1" != -- ]; do ranks+=("$1"); shift; done
[ $# -gt 0 ] && shift
[ ${#ranks[@]} -eq 0 ] && ranks=(2 4 8)
# Open MPI in a container without network, as tests/mpi_tests.sh runs it.
export OMPI_MCA_btl=self,vader OMPI_MCA_btl_vader_single_copy_mechanism=none OMPI_MCA_plm_rsh_agent=false
export OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_hwloc_base_binding_policy=none
status=0
for r in "${ranks[@]}"; do
  mpirun --allow-run-as-root --oversubscribe -np "$r" "$harness" "$@" || status=1
done
exit $status
