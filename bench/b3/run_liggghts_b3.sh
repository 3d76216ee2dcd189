#!/bin/bash
# SPDX-License-Identifier: MIT
# Run LIGGGHTS 3.8.0 (Debian package liggghts) on B3, the 30 mm test stand filled and pressurised, in a
# scratch folder, and print particle-steps per second from LIGGGHTS' own loop time of the timed run.
# usage: bench/b3/run_liggghts_b3.sh [ranks (1)] [steps (2000)]
# env:   B3_LAW     hertz_mindlin (default: gran model hertz, from the Hertz-Mindlin fill) or hysteretic (in.b3's
#                   counterpart of granutherm's hysteretic law, from the hysteretic fill)
#        B3_CACHE   the fills, meshes and data files (bench/b3/prepare_b3.sh; default /tmp/granutherm_b3). The
#                   fills must exist (prepare_b3.sh fill: about half an hour per law); the rest is made here once
#        GT_EXE     granutherm binary (only for prepare_b3.sh's checks; default build/app/granutherm)
#        B3_KEEP=1  keep the scratch folder (log.txt, out.txt) and print its path
#        B3_WARMUP  untimed steps before the timed run (default 200, as granutherm's bench)
#        B3_DUMP    > 0: a particle dump every that many steps (dump.b3 in the scratch folder; implies B3_KEEP)
#        B3_VARS    more in.b3 variables as "name value ..." pairs (e.g. "phase 0": the screw mesh unturned)
# last line: "liggghts b3: P particles, S steps, R ranks, X particle-steps/s" (P = mean atom count of the
#            thermo lines of the timed run)
set -eu
ranks=${1:-1} steps=${2:-2000}
case "$ranks" in ''|*[!0-9]*) echo "run_liggghts_b3.sh: ranks must be a number, not '$ranks'" >&2; exit 2 ;; esac
case "$steps" in ''|*[!0-9]*) echo "run_liggghts_b3.sh: steps must be a number, not '$steps'" >&2; exit 2 ;; esac
law=${B3_LAW:-hertz_mindlin}
case "$law" in hertz_mindlin) hyst=0 ;; hysteretic) hyst=1 ;;
  *) echo "run_liggghts_b3.sh: B3_LAW must be hertz_mindlin or hysteretic, not '$law'" >&2; exit 2 ;; esac
here=$(cd "$(dirname "$0")" && pwd)
command -v liggghts >/dev/null || { echo "run_liggghts_b3.sh: liggghts not installed (apt-get install liggghts openmpi-bin)" >&2; exit 2; }
command -v mpirun >/dev/null || { echo "run_liggghts_b3.sh: mpirun missing (apt-get install openmpi-bin)" >&2; exit 2; }
cache=$("$here/prepare_b3.sh" liggghts | tail -n 1)
[ -f "$cache/b3_$law.data" ] ||
  { echo "run_liggghts_b3.sh: no $cache/b3_$law.data: the $law fill is missing (bench/b3/prepare_b3.sh fill)" >&2; exit 2; }
warm=${B3_WARMUP:-200}
dump=${B3_DUMP:-0}
work=$(mktemp -d)
if [ "${B3_KEEP:-0}" = 1 ] || [ "$dump" != 0 ]; then
  echo "run_liggghts_b3.sh: scratch folder $work" >&2
else
  trap 'rm -rf "$work"' EXIT
fi
cp "$here/liggghts/in.b3" "$work"/
ln -s "$cache"/screw.stl "$cache"/barrel.stl "$cache"/hopper.stl "$work"/
ln -s "$cache/b3_$law.data" "$work/b3_state.data"
cd "$work"
args=(-in in.b3 -log log.txt)
# B3_VARS first: of two -var with the same name LIGGGHTS keeps the first
# shellcheck disable=SC2086
set -- ${B3_VARS:-}  # split into name value pairs on purpose
while [ $# -ge 2 ]; do args+=(-var "$1" "$2"); shift 2; done
[ $# = 0 ] || { echo "run_liggghts_b3.sh: B3_VARS needs name value pairs" >&2; exit 2; }
args+=(-var nsteps "$steps" -var nwarm "$warm" -var dumpevery "$dump" -var hyst "$hyst"
       -var phase "$(cat "$cache/b3_$law.phase")")
# mpirun also for one rank: a singleton LIGGGHTS loses its error messages here (ORTE show_help)
mpirun --allow-run-as-root -np "$ranks" liggghts "${args[@]}" >out.txt 2>&1 || { tail -n 30 out.txt >&2; exit 1; }
loop=$(grep 'Loop time of' out.txt | tail -n 1 | awk '{print $4}')
[ -n "$loop" ] || { tail -n 30 out.txt >&2; exit 1; }
# mean atom count over the thermo lines of the last run (between its "Step Atoms" header and "Loop time")
atoms=$(awk '/^ *Step +Atoms/ {n=0; s=0; on=1; next} /^Loop time/ {on=0} on && $1 ~ /^[0-9]+$/ {s+=$2; n++} END {if (n) printf "%.0f", s/n}' out.txt)
[ -n "$atoms" ] || { echo "run_liggghts_b3.sh: no thermo lines in out.txt" >&2; tail -n 30 out.txt >&2; exit 1; }
rate=$(awk -v p="$atoms" -v s="$steps" -v t="$loop" 'BEGIN{printf "%.4g", p*s/t}')
echo "liggghts b3 ($law): $atoms particles, $steps steps, $ranks ranks, $rate particle-steps/s"
