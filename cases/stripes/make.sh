#!/bin/bash
# The DEM stripe sweep of docs/stripes_dem.md, end to end (one run at a time, one core each):
#   cases/stripes/make.sh [RUNDIR]      (default /tmp/stripes-sweep; the runs' files are ~20 MB each)
# Each line of sweep.txt: analysis run case theta[deg] k_n[rho_s g d^2] t_end fit_from fit_to [sqrt(d/g)]
# [option value ...]: -stripes_* options go to the analysis, any other to the run (e.g. -dem_seed 2)
# (a run named twice is resumed, with nothing left to do, and analysed again over another window).
# fit_to ends the growth-rate window before the first overlap warning (> 1% d) of that run.
set -e
here=$(cd "$(dirname "$0")" && pwd)
bin=${STRIPES:-$here/../../build/bin/stripes}
dir=${1:-/tmp/stripes-sweep}
mkdir -p "$dir" && cd "$dir"
export OMP_NUM_THREADS=1
while read -r name run case theta kn tend from to extra; do
  case "$name" in ''|\#*) continue ;; esac
  run_opts=(); an_opts=()
  set -- $extra
  while [ $# -gt 1 ]; do
    case "$1" in -stripes_*) an_opts+=("$1" "$2") ;; *) run_opts+=("$1" "$2") ;; esac
    shift 2
  done
  base=base_${case%.yaml}.h5
  [ -f "$base" ] || nice -n 15 "$bin" dem base "$here/$case" -output "$base"
  nice -n 15 "$bin" dem run "$here/$case" -dem_base_file "$base" -dem_threads 1 -dem_theta "$theta" \
    -dem_kn "$kn" -dem_t_end "$tend" -output "$run.h5" \
    -cg_every 200 -cg_coordinates yz -cg_dy 1.0 -cg_dz 1.0 -cg_z_max 45 -cg_block_dt 5 "${run_opts[@]}" >> "$run.log" 2>&1
  "$bin" dem stripes "$run.h5" -stripes_t_from "$from" -stripes_t_to "$to" -output "$here/${name}_stripes.h5" \
    "${an_opts[@]}" -csv "$name.csv" | tee "$name.stripes.txt"
done < "$here/sweep.txt"
# the summary: one header, one row per analysis in the order of sweep.txt
names=$(grep -v '^#' "$here/sweep.txt" | awk 'NF {print $1}')
{ head -1 "$(echo "$names" | head -1).csv"; for n in $names; do tail -n +2 "$n.csv"; done; } > "$here/dem_sweep.csv"
