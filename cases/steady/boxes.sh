#!/bin/sh
# Box-size check of the steady range (issue 19, docs/dem.md "Flow states"): the calibration box 8 x 8
# twice and three times as wide (8 x 16, 8 x 24; 700 grains per 8 x 8 of area = 10 d of solid), same
# contact law, t = 1000, one base per box. Same rule, same analysis (`cases/steady/states.sh`).
# Usage: cases/steady/boxes.sh [stripes] [ly] [angles...]   (from the repository root; resumable)
set -e
BIN=${1:-build/bin/stripes}
LY=${2:-16}
shift 2 2>/dev/null || true
ANGLES=${*:-"30.5 31 25 29"}
OUT=out/steady_w$LY
mkdir -p "$OUT"
export OMP_NUM_THREADS=1
N=$((700 * ${LY%.*} / 8))
[ -f "$OUT/base.h5" ] || "$BIN" dem base cases/calibration/chute8.yaml -dem_ly "$LY" -output "$OUT/base.h5"
for th in $ANGLES; do
  [ -f "$OUT/done_$th" ] && continue
  kn=5.0e4
  case $th in 3[0-9]*) kn=1.0e5 ;; esac
  /usr/bin/time -f "%e s wall %U s user" -o "$OUT/time_$th.txt" \
    "$BIN" dem run cases/calibration/chute8.yaml -dem_ly "$LY" -dem_n "$N" -dem_theta "$th" -dem_kn "$kn" \
      -dem_base_file "$OUT/base.h5" -dem_t_end 1000 -output "$OUT/run_$th.h5" > "$OUT/log_$th.txt" 2>&1
  touch "$OUT/done_$th"
done
