#!/bin/sh
# Calibration study (issue 10; docs/cg.md, "Calibration study"): how small a box, how soft a
# contact (k_n), how long a time step and how short an averaging time still give the fitted
# rheology of the reference chute within its uncertainty. One factor at a time from the reference
# of make.sh (chute8.yaml: 8 x 8 box, 700 flowing grains ~ 10 d deep, k_n = 5e4, dt = t_c/10,
# coarse-grained from t = 50 in blocks of 10), all at 23 deg (steady, docs/cg.md):
#   box      4 x 4, 6 x 6, 12 x 12  (n scaled with the area: the same depth, the same base recipe)
#   k_n      x0.25, x0.5, x2        (the same base grains; t_c and dt follow k_n)
#   dt       t_c/5, t_c/20
#   averaging time: the first 2..14 complete blocks of the reference (no extra DEM run)
# Every DEM run is t = 0..200 (spin-up 50; 14 complete blocks of 10, t = 50-190, are fitted); a
# rerun resumes unfinished runs from their checkpoints and skips finished ones.
#
# Usage (from the repository root):
#   cases/calibration/study.sh run     [path/to/stripes]   the DEM runs (2.7e9 particle-steps, 9 CPU min)
#   cases/calibration/study.sh analyse [path/to/stripes]   fits -> cases/calibration/study.csv, study.png
# STUDY_DIR (default out/calibration/study) holds the runs, their logs and CPU times.
set -e
STAGE=${1:-analyse}
BIN=${2:-build/bin/stripes}
DIR=${STUDY_DIR:-out/calibration/study}
CASE=cases/calibration/chute8.yaml
THETA=23
mkdir -p "$DIR"
export OMP_NUM_THREADS=1

# name lx(=ly) n kn dt_fraction t_end seed   (run order: cheap first). The reference "ref" is
# make.sh's 23 deg run (the shipped chute_23.h5, which study.py uses when ref has not been run here);
# box4s2, box12s2 place the grains with another seed on the same base (box4 arrests: by chance?
# box12 flows slower than the reference: by chance?).
SETTINGS='box4 4 175 5.0e4 0.1 200 1
dt0.2 8 700 5.0e4 0.2 200 1
kn0.25 8 700 1.25e4 0.1 200 1
kn0.5 8 700 2.5e4 0.1 200 1
box6 6 394 5.0e4 0.1 200 1
kn2 8 700 1.0e5 0.1 200 1
dt0.05 8 700 5.0e4 0.05 200 1
box12 12 1575 5.0e4 0.1 200 1
ref 8 700 5.0e4 0.1 200 1
box4s2 4 175 5.0e4 0.1 200 2
box5 5 273 5.0e4 0.1 200 1
box12s2 12 1575 5.0e4 0.1 200 2'

run_one() {  # name lx n kn dtf t_end seed
  base="$DIR/base_$2.h5"
  [ -f "$base" ] || "$BIN" dem base "$CASE" -dem_lx "$2" -dem_ly "$2" -output "$base" > "$DIR/base_$2.log"
  [ -f "$DIR/$1.t$6.time" ] && return 0
  # CPU seconds (user, system) and wall seconds of this leg; a resumed leg counts only its own time
  /usr/bin/time -f "%U %S %e" -o "$DIR/$1.t$6.part" "$BIN" dem run "$CASE" -dem_theta $THETA \
    -dem_lx "$2" -dem_ly "$2" -dem_n "$3" -dem_kn "$4" -dem_dt_fraction "$5" -dem_t_end "$6" \
    -dem_seed "$7" -dem_base_file "$base" -output "$DIR/$1.h5" > "$DIR/$1.t$6.log" 2>&1
  mv "$DIR/$1.t$6.part" "$DIR/$1.t$6.time"
}

case "$STAGE" in
  run)
    echo "$SETTINGS" | while read -r name lx n kn dtf tend seed; do
      echo "$(date -u +%H:%M:%S) $name t_end=$tend"
      run_one "$name" "$lx" "$n" "$kn" "$dtf" "$tend" "$seed"
    done ;;
  analyse)
    /usr/bin/python3 cases/calibration/study.py "$BIN" "$DIR" "$THETA" ;;
  *) echo "usage: $0 run|analyse [path/to/stripes]" >&2; exit 2 ;;
esac
