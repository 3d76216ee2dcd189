#!/bin/bash
# SPDX-License-Identifier: MIT
# B2 side by side: `granutherm bench b2` (the 30 mm test stand with the analytic screw) and LIGGGHTS 3.8.0
# (Debian package; the same start state and case with STL meshes, bench/b2/run_liggghts_b2.sh), interleaved
# runs, medians and the ratio per thread / MPI rank count. Each run line carries the 1-minute load average
# at its end.
# usage: bench/b2/compare_liggghts_b2.sh [steps (3000)] [runs per code and thread count (3)] [thread counts ("1 2")]
# env:   GT_EXE  granutherm binary (default build/app/granutherm of this repo); it also makes LIGGGHTS' start
#                state once (bench/b2/prepare_b2.sh)
#        OMP_WAIT_POLICY for ours (default passive), OMPI_MCA_mpi_yield_when_idle for LIGGGHTS' MPI (default 1):
#                idle threads / ranks sleep instead of spinning on a shared machine (as bench/compare_liggghts.sh)
#        B2_WARMUP untimed steps before the timed ones, both codes (default 200)
#        B2_LAW   our contact law, `granutherm bench b2 --law` (default hertz_mindlin, LIGGGHTS' law in in.b2;
#                 `hysteretic` is the case's own law)
set -eu
steps=${1:-3000}
runs=${2:-3}
threads=${3:-"1 2"}
case "$steps" in ''|*[!0-9]*) echo "compare_liggghts_b2.sh: steps must be a number, not '$steps'" >&2; exit 2 ;; esac
case "$runs" in ''|*[!0-9]*) echo "compare_liggghts_b2.sh: runs must be a number, not '$runs'" >&2; exit 2 ;; esac
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
export GT_EXE=${GT_EXE:-$repo/build/app/granutherm}
[ -x "$GT_EXE" ] || { echo "compare_liggghts_b2.sh: no granutherm binary at $GT_EXE (build it, or set GT_EXE)" >&2; exit 2; }
command -v liggghts >/dev/null || { echo "compare_liggghts_b2.sh: liggghts not installed (apt-get install liggghts openmpi-bin)" >&2; exit 2; }
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
export OMPI_MCA_mpi_yield_when_idle=${OMPI_MCA_mpi_yield_when_idle:-1}
warm=${B2_WARMUP:-200}
law=${B2_LAW:-hertz_mindlin}
export B2_WARMUP=$warm
"$here/prepare_b2.sh" >/dev/null  # meshes and start state, once, outside the timed loop
median() { sort -g | awk '{a[NR]=$1} END {if (NR%2) print a[(NR+1)/2]; else printf "%.4g\n", (a[NR/2]+a[NR/2+1])/2}'; }
field() { awk -v k="$1" '{for (i = 1; i < NF; i++) if ($(i+1) == k || $(i+1) == k ",") print $i}'; }  # "... X particle-steps/s" -> X
echo "b2 comparison: $steps timed steps after $warm warm-up, $runs interleaved runs per code and thread count, $(nproc) cores"
echo "granutherm: $GT_EXE; LIGGGHTS: $(command -v liggghts) (mpirun -np T)"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg); OMP_WAIT_POLICY=$OMP_WAIT_POLICY," \
  "OMPI_MCA_mpi_yield_when_idle=$OMPI_MCA_mpi_yield_when_idle"
summary=""
for t in $threads; do
  ours=() theirs=()
  for r in $(seq "$runs"); do
    ol=$("$GT_EXE" bench b2 -j "$t" --steps "$steps" --warmup "$warm" --law "$law" | tail -n 1)
    o=$(echo "$ol" | field particle-steps/s) op=$(echo "$ol" | field particles)
    ll=$(OMP_NUM_THREADS=1 "$here/run_liggghts_b2.sh" "$t" "$steps" | tail -n 1)
    l=$(echo "$ll" | field particle-steps/s) lp=$(echo "$ll" | field particles)
    if [ -z "$o" ] || [ -z "$l" ]; then echo "compare_liggghts_b2.sh: no rate in '$ol' / '$ll'" >&2; exit 1; fi
    echo "  threads/ranks $t run $r: granutherm $o ($op particles)  liggghts $l ($lp particles)  (load $(cut -d' ' -f1 /proc/loadavg))"
    ours+=("$o") theirs+=("$l")
  done
  mo=$(printf '%s\n' "${ours[@]}" | median)
  ml=$(printf '%s\n' "${theirs[@]}" | median)
  ratio=$(awk -v a="$mo" -v b="$ml" 'BEGIN{printf "%.1f", a/b}')
  summary+="threads/ranks $t: granutherm median $mo, liggghts median $ml particle-steps/s, ratio $ratio"$'\n'
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%s' "$summary"
