#!/bin/bash
# SPDX-License-Identifier: MIT
# Do both codes see the same B3 state? Runs each code once from the same fill for W + N steps with the state
# written at the start and at the end, and prints compare_state_b3.py's lines for both (counts, kinetic energy,
# contacts from positions and coordination number, overlaps, wall contacts, solid fraction by stretch).
#   granutherm: `granutherm run` of the fill's own case (run.h5 /meta case_yaml) continued with --restart from
#     its checkpoint.bin to t0 + (W + N) dt: a frame at t0 (the first iteration) and the run's final frame;
#   LIGGGHTS: bench/b3/run_liggghts_b3.sh with B3_DUMP = W (dumps at steps 0, W, 2W, ..., W + N).
# usage: bench/b3/compare_state_b3.sh [law (hertz_mindlin)] [steps N (2000)]
# env:   GT_EXE, B3_CACHE, B3_WARMUP (W, default 200; N must be a multiple of W) as for compare_liggghts_b3.sh
set -eu
law=${1:-hertz_mindlin} steps=${2:-2000}
case "$steps" in ''|*[!0-9]*) echo "compare_state_b3.sh: steps must be a number, not '$steps'" >&2; exit 2 ;; esac
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
exe=${GT_EXE:-$repo/build/app/granutherm}
cache=${B3_CACHE:-/tmp/granutherm_b3}
warm=${B3_WARMUP:-200}
py=/usr/bin/python3
[ $((steps % warm)) = 0 ] || { echo "compare_state_b3.sh: steps ($steps) must be a multiple of B3_WARMUP ($warm)" >&2; exit 2; }
fill="$cache/fill_$law"
[ -f "$fill/stamp" ] || { echo "compare_state_b3.sh: no finished $law fill in $fill (bench/b3/prepare_b3.sh fill)" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
# the fill's resolved case, its time step and end time
$py - "$fill/run.h5" "$work/case.yaml" >"$work/t_end" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "r") as f:
    meta = f["meta"].attrs
    open(sys.argv[2], "w").write(meta["case_yaml"] if isinstance(meta["case_yaml"], str) else meta["case_yaml"].decode())
    dt = float(meta["time_step_s"])
    t0 = float(f["frame_index/time"][:].max())
print(dt, t0)
PY
read -r dt t0 <"$work/t_end"
total=$((warm + steps))
t1=$(awk -v t="$t0" -v d="$dt" -v n="$total" 'BEGIN{printf "%.17g", t + n * d}')
echo "state check, law $law: $total steps (W = $warm, N = $steps) from t0 = $t0 s, dt = $dt s, to $t1 s"
OMP_WAIT_POLICY=passive "$exe" run "$work/case.yaml" -o "$work/gt" -j 1 -q --restart "$fill/checkpoint.bin" \
  --set "feed_run.duration=$t1 s" >"$work/gt.log" 2>&1 || { tail -n 20 "$work/gt.log" >&2; exit 1; }
B3_LAW=$law B3_DUMP=$warm B3_KEEP=1 "$here/run_liggghts_b3.sh" 1 "$steps" 2>"$work/lg.err" >"$work/lg.out" ||
  { cat "$work/lg.err" >&2; exit 1; }
lw=$(sed -n 's/^run_liggghts_b3.sh: scratch folder //p' "$work/lg.err")
$py "$here/compare_state_b3.py" --gt "$fill:last" --gt "$work/gt:first" --gt "$work/gt:last" \
  --liggghts "$lw/dump.b3:0" --liggghts "$lw/dump.b3:$warm" --liggghts "$lw/dump.b3:$total" \
  --label "fill's last frame" --label "granutherm step 0" --label "granutherm step $total" \
  --label "LIGGGHTS step 0" --label "LIGGGHTS step $warm" --label "LIGGGHTS step $total"
echo "LIGGGHTS' own thermo lines (cnavg: its contacts per atom, from its neighbour lists; nzone, zmass: the outlet zone; npast: past the outlet plane):"
sed -n '/^ *Step *Atoms/,/^Loop time/p' "$lw/out.txt" | grep -v '^Loop time'
rm -rf "$lw"
