#!/bin/bash
# SPDX-License-Identifier: MIT
# Make (once) the LIGGGHTS inputs of B2 that are not in git: the STL meshes (make_stl.py) and the initial
# fill as a LIGGGHTS data file (granutherm's own fill: `granutherm run` for a few steps, frame 0 of run.h5,
# fill_to_data.py). Prints the folder. Remade when the case file or the scripts change.
# env: GT_EXE (default build/app/granutherm of this repo), B2_CACHE (default ${TMPDIR:-/tmp}/granutherm_b2_liggghts),
#      B2_STL_ARGS more make_stl.py arguments, e.g. "--max-deviation 100" (part of the cache's stamp)
set -eu
here=$(cd "$(dirname "$0")" && pwd)
repo=$(cd "$here/../.." && pwd)
case_file="$repo/cases/test_stand_30mm.yaml"
cache=${B2_CACHE:-${TMPDIR:-/tmp}/granutherm_b2_liggghts}
exe=${GT_EXE:-$repo/build/app/granutherm}
py=/usr/bin/python3
[ -f "$case_file" ] || { echo "prepare_b2.sh: missing $case_file" >&2; exit 2; }
stl_args=${B2_STL_ARGS:-}
stamp=$( (cat "$case_file" "$here/make_stl.py" "$here/fill_to_data.py" "$here/../lammps_data.py"; echo "$stl_args") | sha256sum | cut -c1-16)
if [ -f "$cache/stamp" ] && [ "$(cat "$cache/stamp")" = "$stamp" ] && [ -f "$cache/b2_fill.data" ]; then
  echo "$cache"; exit 0
fi
[ -x "$exe" ] || { echo "prepare_b2.sh: no granutherm binary at $exe (build it, or set GT_EXE)" >&2; exit 2; }
$py -c 'import numpy, yaml, h5py' 2>/dev/null || { echo "prepare_b2.sh: needs python3-numpy, python3-yaml, python3-h5py" >&2; exit 2; }
mkdir -p "$cache"
rm -f "$cache/stamp"
# shellcheck disable=SC2086
$py "$here/make_stl.py" --case "$case_file" --out "$cache" $stl_args >"$cache/make_stl.log" || { cat "$cache/make_stl.log" >&2; exit 1; }
fill="$cache/fill_run"
rm -rf "$fill"
# a few steps are enough: frame 0 (t = 0) holds the channel fill and the first flood-feed layer
# B2's state: the zone outlet and the loose channel fill (the case's run defaults are the plate and compacted)
"$exe" run "$case_file" -o "$fill" -j 1 -q --set feed_run.duration=20us --set feed_run.measure_after=10us \
  --set outlet.back_pressure_by=zone --set feed_run.initial_fill=channel --set feed_run.until=duration \
  >"$cache/fill_run.log" 2>&1 || { tail -n 20 "$cache/fill_run.log" >&2; exit 1; }
# shellcheck disable=SC2046
$py "$here/fill_to_data.py" "$fill" "$cache/b2_fill.data" --box $(cat "$cache/box.txt") >"$cache/fill_to_data.log" \
  || { cat "$cache/fill_to_data.log" >&2; exit 1; }
echo "$stamp" >"$cache/stamp"
cat "$cache/make_stl.log" "$cache/fill_to_data.log" >&2
echo "$cache"
