#!/bin/bash
# SPDX-License-Identifier: MIT
# B3 side by side: `granutherm bench b3` (the 30 mm test stand filled and pressurised, analytic screw,
# continued from a fill run's checkpoint) and LIGGGHTS 3.8.0 (Debian package; the same particles with STL
# meshes, bench/b3/run_liggghts_b3.sh), interleaved runs, medians and the ratio per contact law and thread /
# MPI rank count. Each run line carries the 1-minute load average at its end.
# usage: bench/b3/compare_liggghts_b3.sh [steps (2000)] [runs per code, law and thread count (3)] [thread counts ("1 2")]
# env:   GT_EXE   granutherm binary (default build/app/granutherm of this repo)
#        B3_CACHE the fills and LIGGGHTS' inputs (bench/b3/prepare_b3.sh; default /tmp/granutherm_b3). The fills
#                 take about half an hour per law (one core) and are not made here: run `bench/b3/prepare_b3.sh fill` first
#        B3_LAWS  the contact laws (default "hertz_mindlin hysteretic"): ours from the fill made with that law;
#                 LIGGGHTS with gran model hertz, or for hysteretic in.b3's hooke/stiffness counterpart
#        OMP_WAIT_POLICY for ours (default passive), OMPI_MCA_mpi_yield_when_idle for LIGGGHTS' MPI (default 1):
#                 idle threads / ranks sleep instead of spinning on a shared machine (as bench/compare_liggghts.sh)
#        B3_WARMUP untimed steps before the timed ones, both codes (default 200)
set -eu
steps=${1:-2000}
runs=${2:-3}
threads=${3:-"1 2"}
case "$steps" in ''|*[!0-9]*) echo "compare_liggghts_b3.sh: steps must be a number, not '$steps'" >&2; exit 2 ;; esac
case "$runs" in ''|*[!0-9]*) echo "compare_liggghts_b3.sh: runs must be a number, not '$runs'" >&2; exit 2 ;; esac
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
export GT_EXE=${GT_EXE:-$repo/build/app/granutherm}
[ -x "$GT_EXE" ] || { echo "compare_liggghts_b3.sh: no granutherm binary at $GT_EXE (build it, or set GT_EXE)" >&2; exit 2; }
command -v liggghts >/dev/null || { echo "compare_liggghts_b3.sh: liggghts not installed (apt-get install liggghts openmpi-bin)" >&2; exit 2; }
export OMP_WAIT_POLICY=${OMP_WAIT_POLICY:-passive}
export OMPI_MCA_mpi_yield_when_idle=${OMPI_MCA_mpi_yield_when_idle:-1}
warm=${B3_WARMUP:-200}
laws=${B3_LAWS:-hertz_mindlin hysteretic}
export B3_WARMUP=$warm
cache=${B3_CACHE:-/tmp/granutherm_b3}
export B3_CACHE=$cache
for law in $laws; do
  [ -f "$cache/fill_$law/stamp" ] ||
    { echo "compare_liggghts_b3.sh: no finished $law fill in $cache/fill_$law (bench/b3/prepare_b3.sh fill)" >&2; exit 2; }
done
"$here/prepare_b3.sh" liggghts >/dev/null  # meshes and data files, once, outside the timed loop
median() { sort -g | awk '{a[NR]=$1} END {if (NR%2) print a[(NR+1)/2]; else printf "%.4g\n", (a[NR/2]+a[NR/2+1])/2}'; }
field() { awk -v k="$1" '{for (i = 1; i < NF; i++) if ($(i+1) == k || $(i+1) == k ",") print $i}'; }  # "... X particle-steps/s" -> X
echo "b3 comparison: $steps timed steps after $warm warm-up, $runs interleaved runs per code, law and thread count, $(nproc) cores"
echo "granutherm: $GT_EXE; LIGGGHTS: $(command -v liggghts) (mpirun -np T); start states: $cache/fill_LAW"
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg); OMP_WAIT_POLICY=$OMP_WAIT_POLICY," \
  "OMPI_MCA_mpi_yield_when_idle=$OMPI_MCA_mpi_yield_when_idle"
summary=""
for law in $laws; do
  for t in $threads; do
    ours=() theirs=()
    for r in $(seq "$runs"); do
      ol=$("$GT_EXE" bench b3 --start "$cache/fill_$law" -j "$t" --steps "$steps" --warmup "$warm" --law "$law" | tail -n 1)
      o=$(echo "$ol" | field particle-steps/s) op=$(echo "$ol" | field particles)
      ll=$(B3_LAW=$law OMP_NUM_THREADS=1 "$here/run_liggghts_b3.sh" "$t" "$steps" | tail -n 1)
      l=$(echo "$ll" | field particle-steps/s) lp=$(echo "$ll" | field particles)
      if [ -z "$o" ] || [ -z "$l" ]; then echo "compare_liggghts_b3.sh: no rate in '$ol' / '$ll'" >&2; exit 1; fi
      echo "  $law threads/ranks $t run $r: granutherm $o ($op particles)  liggghts $l ($lp particles)  (load $(cut -d' ' -f1 /proc/loadavg))"
      ours+=("$o") theirs+=("$l")
    done
    mo=$(printf '%s\n' "${ours[@]}" | median)
    ml=$(printf '%s\n' "${theirs[@]}" | median)
    ratio=$(awk -v a="$mo" -v b="$ml" 'BEGIN{printf "%.1f", a/b}')
    summary+="$law threads/ranks $t: granutherm median $mo, liggghts median $ml particle-steps/s, ratio $ratio"$'\n'
  done
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
printf '%s' "$summary"
