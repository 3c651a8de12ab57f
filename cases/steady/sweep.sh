#!/bin/sh
# The DEM's steady range (issue 19, docs/dem.md "Flow states"): one uniform chute per angle in the
# calibration box (cases/calibration/chute8.yaml: 8 x 8, 700 flowing grains = 10 d of solid, the
# PRL's contact law), run to t = 1000 and coarse-grained in z from t = 50 in blocks of 10.
# k_n follows the PRL's 1 % overlap rule, k_n >= 1e5 (U/11)^2 (docs/stripes_dem.md): 5e4 serves
# U <= 7.8, 1e5 U <= 11; the recorded /series/max_overlap checks it afterwards.
# Each run checkpoints every 2 time units; rerunning this script resumes an interrupted run
# bit for bit (no -dem_fresh) and skips finished ones.
# Usage: cases/steady/sweep.sh [stripes] [angles...]   (from the repository root)
set -e
BIN=${1:-build/bin/stripes}
if [ $# -gt 0 ]; then shift; fi
ANGLES=${*:-"22 28 30 31 32 21 20 29 26 24 33 27 25 23"}
OUT=out/steady
mkdir -p "$OUT"
export OMP_NUM_THREADS=1
[ -f "$OUT/base.h5" ] || "$BIN" dem base cases/calibration/chute8.yaml -output "$OUT/base.h5"
for th in $ANGLES; do
  [ -f "$OUT/done_$th" ] && continue
  kn=5.0e4
  case $th in 3[0-9]*) kn=1.0e5 ;; esac
  /usr/bin/time -f "%e s wall %U s user" -o "$OUT/time_$th.txt" \
    "$BIN" dem run cases/calibration/chute8.yaml -dem_theta "$th" -dem_kn "$kn" -dem_base_file "$OUT/base.h5" \
      -dem_t_end 1000 -output "$OUT/run_$th.h5" > "$OUT/log_$th.txt" 2>&1
  touch "$OUT/done_$th"
done
