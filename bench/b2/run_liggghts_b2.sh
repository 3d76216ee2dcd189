#!/bin/bash
# SPDX-License-Identifier: MIT
# Run LIGGGHTS 3.8.0 (Debian package liggghts) on B2, the 30 mm test stand, in a scratch folder and print
# particle-steps per second from LIGGGHTS' own loop time of the timed run.
# usage: bench/b2/run_liggghts_b2.sh [ranks (1)] [steps (5000)]
# env:   GT_EXE     granutherm binary that makes the initial fill (default build/app/granutherm of this repo)
#        B2_CACHE   folder for the meshes and the data file, made once (default ${TMPDIR:-/tmp}/granutherm_b2_liggghts)
#        B2_STL_ARGS more make_stl.py arguments (e.g. "--max-deviation 100"; use another B2_CACHE for them)
#        B2_KEEP=1  keep the scratch folder (log.txt, out.txt) and print its path
#        B2_WARMUP  untimed steps before the timed run (default 200, as granutherm's bench)
#        B2_DUMP    > 0: a particle dump every that many steps (dump.b2 in the scratch folder; implies B2_KEEP)
#        B2_VARS    more in.b2 variables as "name value ..." pairs, e.g. "spin 0" or "walls 0" (timing breakdown)
# last line: "liggghts b2: P particles, S steps, R ranks, X particle-steps/s" (P = mean atom count of the
#            thermo lines of the timed run)
set -eu
ranks=${1:-1} steps=${2:-5000}
case "$ranks" in ''|*[!0-9]*) echo "run_liggghts_b2.sh: ranks must be a number, not '$ranks'" >&2; exit 2 ;; esac
case "$steps" in ''|*[!0-9]*) echo "run_liggghts_b2.sh: steps must be a number, not '$steps'" >&2; exit 2 ;; esac
here=$(cd "$(dirname "$0")" && pwd)
command -v liggghts >/dev/null || { echo "run_liggghts_b2.sh: liggghts not installed (apt-get install liggghts openmpi-bin)" >&2; exit 2; }
command -v mpirun >/dev/null || { echo "run_liggghts_b2.sh: mpirun missing (apt-get install openmpi-bin)" >&2; exit 2; }
cache=$("$here/prepare_b2.sh")
warm=${B2_WARMUP:-200}
dump=${B2_DUMP:-0}
work=$(mktemp -d)
if [ "${B2_KEEP:-0}" = 1 ] || [ "$dump" != 0 ]; then
  echo "run_liggghts_b2.sh: scratch folder $work" >&2
else
  trap 'rm -rf "$work"' EXIT
fi
cp "$here/liggghts/in.b2" "$work"/
ln -s "$cache"/screw.stl "$cache"/barrel.stl "$cache"/hopper.stl "$cache"/b2_fill.data "$work"/
cd "$work"
args=(-in in.b2 -var nsteps "$steps" -var nwarm "$warm" -var dumpevery "$dump" -log log.txt)
# shellcheck disable=SC2086
set -- ${B2_VARS:-}  # split into name value pairs on purpose
while [ $# -ge 2 ]; do args+=(-var "$1" "$2"); shift 2; done
[ $# = 0 ] || { echo "run_liggghts_b2.sh: B2_VARS needs name value pairs" >&2; exit 2; }
# mpirun also for one rank: a singleton LIGGGHTS loses its error messages here (ORTE show_help)
mpirun --allow-run-as-root -np "$ranks" liggghts "${args[@]}" >out.txt 2>&1 || { tail -n 30 out.txt >&2; exit 1; }
loop=$(grep 'Loop time of' out.txt | tail -n 1 | awk '{print $4}')
[ -n "$loop" ] || { tail -n 30 out.txt >&2; exit 1; }
# mean atom count over the thermo lines of the last run (between its "Step Atoms" header and "Loop time")
atoms=$(awk '/^ *Step +Atoms/ {n=0; s=0; on=1; next} /^Loop time/ {on=0} on && $1 ~ /^[0-9]+$/ {s+=$2; n++} END {if (n) printf "%.0f", s/n}' out.txt)
[ -n "$atoms" ] || { echo "run_liggghts_b2.sh: no thermo lines in out.txt" >&2; tail -n 30 out.txt >&2; exit 1; }
rate=$(awk -v p="$atoms" -v s="$steps" -v t="$loop" 'BEGIN{printf "%.4g", p*s/t}')
echo "liggghts b2: $atoms particles, $steps steps, $ranks ranks, $rate particle-steps/s"
