#!/bin/sh
# Box-size, base and depth checks of the steady range (issue 19, docs/dem.md "Flow states"): the
# calibration box 8 x 8 at other widths (8 x 16, 8 x 24), other seeds (each seed pours its own base:
# the base is a confound of the width study) and other depths of solid (700 grains per 8 x 8 of area
# = 10 d of solid). Same contact law, t = 1000, one base per box and seed. Same rule, same analysis
# (`cases/steady/states.sh`).
# Usage: [SEED=s] [SOLID=h] [T_END=t] cases/steady/boxes.sh [stripes] [ly] [angles...]
#        (from the repository root; resumable; SEED=1, SOLID=10 are the defaults and write
#        out/steady_w<ly>, others out/steady_w<ly>_s<seed> and out/steady_w<ly>_h<solid>; T_END > 1000
#        continues a finished run from its checkpoint, bit for bit, to t = T_END)
set -e
BIN=${1:-build/bin/stripes}
LY=${2:-16}
shift 2 2>/dev/null || true
ANGLES=${*:-"30.5 31 25 29"}
SEED=${SEED:-1}
SOLID=${SOLID:-10}
T_END=${T_END:-1000}
OUT=out/steady_w$LY
[ "$SEED" = 1 ] || OUT=${OUT}_s$SEED
[ "$SOLID" = 10 ] || OUT=${OUT}_h$SOLID
mkdir -p "$OUT"
export OMP_NUM_THREADS=1
N=$((700 * ${LY%.*} * SOLID / 80))
[ -f "$OUT/base.h5" ] || "$BIN" dem base cases/calibration/chute8.yaml -dem_ly "$LY" -dem_seed "$SEED" -output "$OUT/base.h5"
for th in $ANGLES; do
  done=$OUT/done_$th
  [ "$T_END" = 1000 ] || done=${done}_t$T_END
  [ -f "$done" ] && continue
  kn=5.0e4
  case $th in 3[0-9]*) kn=1.0e5 ;; esac
  # the 1 % overlap rule k_n ∝ U^2 with Bagnold's U ∝ h^(3/2): k_n scales like (SOLID/10)^3
  kn=$(awk -v k="$kn" -v h="$SOLID" 'BEGIN { printf "%.3g", k * (h / 10) ^ 3 }')
  /usr/bin/time -a -f "%e s wall %U s user" -o "$OUT/time_$th.txt" \
    "$BIN" dem run cases/calibration/chute8.yaml -dem_ly "$LY" -dem_n "$N" -dem_seed "$SEED" -dem_theta "$th" \
      -dem_kn "$kn" -dem_base_file "$OUT/base.h5" -dem_t_end "$T_END" -output "$OUT/run_$th.h5" >> "$OUT/log_$th.txt" 2>&1
  touch "$done"
done
