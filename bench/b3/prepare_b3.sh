#!/bin/bash
# SPDX-License-Identifier: MIT
# Make (once) the filled, pressurised start states of B3 and LIGGGHTS' inputs, none of them in git:
#  1. one fill run per contact law: `granutherm run cases/test_stand_30mm.yaml -j 1` from the case's loose
#     initial fill for B3_DURATION of simulated time (the channel fills and the back-pressure zone fills and
#     pushes), with the law set by --set contact.normal_law=LAW; it ends with checkpoint.bin (the state B3
#     restarts from) and the last frame of run.h5 (the same state as particles). A checkpoint cannot change
#     the law (the System's checkpoint refuses another normal law), so each law gets its own fill;
#  2. LIGGGHTS' inputs: the STL meshes (bench/b2/make_stl.py) and, per finished fill, its last frame as a data
#     file with the screw's phase at that time (bench/b3/state_to_data.py).
# Folder: ${B3_CACHE:-/tmp/granutherm_b3}: fill_hertz_mindlin/, fill_hysteretic/ (each a `granutherm run`
# output folder with fill.log, stamp), b3_LAW.data and b3_LAW.phase, the meshes. Prints the folder. Each part is remade when
# its inputs change (case file, overrides, scripts; the fill also when the binary's version line changes).
# usage: bench/b3/prepare_b3.sh [fill|liggghts|all (default)]
# env: GT_EXE (default build/app/granutherm of this repo; the fill runs a copy of it, B3_CACHE/granutherm),
#      B3_CACHE, B3_LAWS (default "hertz_mindlin hysteretic"), B3_DURATION (default "1.5 s"),
#      B3_MEASURE_AFTER (default "1 s": the window of summary.json's throughput, torque and stationarity),
#      B3_STL_ARGS more make_stl.py arguments (part of the stamp)
# The fill of one law took 27 min on one core of the shared 2-core machine (5800 granules at the end, about
# 3.2e6 particle-steps/s); run it in the background:
#   nohup nice -n 10 bench/b3/prepare_b3.sh fill >/dev/null 2>&1 &   # the log is B3_CACHE/fill_LAW/fill.log
main() {
  set -eu
  local what=${1:-all}
  case "$what" in fill|liggghts|all) ;; *) echo "prepare_b3.sh: unknown part '$what' (fill, liggghts, all)" >&2; return 2 ;; esac
  local here repo case_file cache exe py
  here=$(cd "$(dirname "$0")" && pwd)
  repo=$(cd "$here/../.." && pwd)
  case_file="$repo/cases/test_stand_30mm.yaml"
  cache=${B3_CACHE:-/tmp/granutherm_b3}
  exe=${GT_EXE:-$repo/build/app/granutherm}
  py=/usr/bin/python3
  [ -f "$case_file" ] || { echo "prepare_b3.sh: missing $case_file" >&2; return 2; }
  [ -x "$exe" ] || { echo "prepare_b3.sh: no granutherm binary at $exe (build it, or set GT_EXE)" >&2; return 2; }
  mkdir -p "$cache"
  local duration=${B3_DURATION:-1.5 s} measure=${B3_MEASURE_AFTER:-1 s}
  local laws=${B3_LAWS:-hertz_mindlin hysteretic}
  if [ "$what" != liggghts ]; then
    local law
    for law in $laws; do
      fill_one "$law" || return 1
    done
  fi
  if [ "$what" != fill ]; then
    liggghts_inputs || return 1
  fi
  echo "$cache"
}

# One fill run; skipped when its stamp (case, overrides, binary version) is that of a finished run.
fill_one() {
  local law=$1 dir="$cache/fill_$1"
  # B3's state: the zone outlet from the loose channel fill (the case's run defaults are the plate, the
  # compacted fill and run-until-stationary), as its LIGGGHTS side (liggghts/in.b3) models it
  local sets=(--set "feed_run.duration=$duration" --set "feed_run.measure_after=$measure"
              --set "contact.normal_law=$law" --set outlet.back_pressure_by=zone
              --set feed_run.initial_fill=channel --set feed_run.until=duration)
  local version stamp
  version=$("$exe" --version | head -n 1)
  stamp=$( (cat "$case_file"; printf '%s\n' "${sets[@]}" "$version") | sha256sum | cut -c1-16)
  if [ -f "$dir/stamp" ] && [ "$(cat "$dir/stamp")" = "$stamp" ] && [ -f "$dir/checkpoint.bin" ] &&
     [ -f "$dir/summary.json" ]; then
    return 0
  fi
  rm -rf "$dir"
  mkdir -p "$dir"
  cp "$exe" "$cache/granutherm"  # a rebuild of $exe during the run does not touch the running binary
  echo "prepare_b3.sh: fill run, law $law, ${sets[*]}; log $dir/fill.log" >&2
  {
    echo "# $version; started $(date -u '+%Y-%m-%d %H:%M:%S UTC'); load $(cut -d' ' -f1-3 /proc/loadavg)"
    echo "# $cache/granutherm run $case_file -o $dir -j 1 ${sets[*]}"
  } >"$dir/fill.log"
  OMP_WAIT_POLICY=passive "$cache/granutherm" run "$case_file" -o "$dir" -j 1 "${sets[@]}" >>"$dir/fill.log" 2>&1 ||
    { echo "prepare_b3.sh: the fill run failed; see $dir/fill.log" >&2; tail -n 20 "$dir/fill.log" >&2; return 1; }
  echo "# ended $(date -u '+%Y-%m-%d %H:%M:%S UTC'); load $(cut -d' ' -f1-3 /proc/loadavg)" >>"$dir/fill.log"
  echo "$stamp" >"$dir/stamp"
}

# LIGGGHTS' inputs: the meshes (once) and a data file per law whose fill is finished (b3_LAW.data, its screw
# phase in b3_LAW.phase); at least the Hertz-Mindlin one (LIGGGHTS' own law in in.b3).
liggghts_inputs() {
  local stl_args=${B3_STL_ARGS:-} stamp law fill
  $py -c 'import numpy, yaml, h5py' 2>/dev/null ||
    { echo "prepare_b3.sh: needs python3-numpy, python3-yaml, python3-h5py" >&2; return 2; }
  [ -f "$cache/fill_hertz_mindlin/stamp" ] ||
    { echo "prepare_b3.sh: no finished Hertz-Mindlin fill in $cache/fill_hertz_mindlin (run: bench/b3/prepare_b3.sh fill)" >&2; return 2; }
  stamp=$( (cat "$case_file" "$repo/bench/b2/make_stl.py"; echo "$stl_args") | sha256sum | cut -c1-16)
  if [ ! -f "$cache/stl.stamp" ] || [ "$(cat "$cache/stl.stamp")" != "$stamp" ]; then
    rm -f "$cache/stl.stamp"
    # shellcheck disable=SC2086
    $py "$repo/bench/b2/make_stl.py" --case "$case_file" --out "$cache" $stl_args >"$cache/make_stl.log" ||
      { cat "$cache/make_stl.log" >&2; return 1; }
    echo "$stamp" >"$cache/stl.stamp"
    cat "$cache/make_stl.log" >&2
  fi
  for law in hertz_mindlin hysteretic; do
    fill="$cache/fill_$law"
    [ -f "$fill/stamp" ] || continue
    stamp=$( (cat "$here/state_to_data.py" "$here/../lammps_data.py" "$fill/stamp" "$cache/stl.stamp") | sha256sum | cut -c1-16)
    if [ -f "$cache/b3_$law.stamp" ] && [ "$(cat "$cache/b3_$law.stamp")" = "$stamp" ] && [ -f "$cache/b3_$law.data" ]; then
      continue
    fi
    rm -f "$cache/b3_$law.stamp"
    # shellcheck disable=SC2046
    $py "$here/state_to_data.py" "$fill" "$cache/b3_$law.data" --box $(cat "$cache/box.txt") \
      --phase-file "$cache/b3_$law.phase" >"$cache/state_to_data_$law.log" ||
      { cat "$cache/state_to_data_$law.log" >&2; return 1; }
    echo "$stamp" >"$cache/b3_$law.stamp"
    cat "$cache/state_to_data_$law.log" >&2
  done
}

main "$@"; exit $?
