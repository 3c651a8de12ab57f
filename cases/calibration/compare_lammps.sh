#!/bin/sh
# DEM vs LAMMPS (docs/cg.md, "Our DEM and LAMMPS"): a calibration chute continued by LAMMPS for 150
# time units from our state at t = T0, coarse-grained by `stripes cg` and fitted like the shipped
# chute_<angle>.h5 (ours, t = 50-200). T0 = 200 (the default) starts from the end of make.sh's run
# (out/calibration/run_<angle>.h5, needed); T0 = 50 runs our DEM to t = 50 itself (a quarter of a
# make.sh run), so that LAMMPS covers the same t = 50-200 from the same state as the shipped file.
# Needs `lmp` (Debian's lammps). Prints the table rows of docs/cg.md (compare.py: ours, LAMMPS,
# |difference| in combined sigma) and writes them to $OUT/compare.csv.
# With the angle "all" (after the runs at 22, 23, 24 and the same T0): no run, the three chutes of
# each code fitted together (I = 0.025-0.2: the cubic mu(I) is determined), ours against LAMMPS.
# Usage: cases/calibration/compare_lammps.sh [path/to/stripes] [angle (23) | all] [T0 (200)]
#        (from the repository root)
set -e
BIN=${1:-build/bin/stripes}
TH=${2:-23}
T0=${3:-200}
OUT=out/calibration/lammps$TH
[ "$T0" = 200 ] || OUT=${OUT}_t$T0
command -v lmp > /dev/null || { echo "no lmp: skipped"; exit 0; }
mkdir -p "$OUT"
if [ "$TH" = all ]; then
  suffix=""; [ "$T0" = 200 ] || suffix=_t$T0
  ours=cases/calibration/chute_22.h5,cases/calibration/chute_23.h5,cases/calibration/chute_24.h5
  lammps=$(for th in 22 23 24; do printf '%s,' "out/calibration/lammps$th$suffix/cg.h5"; done | sed 's/,$//')
  "$BIN" fit cases/calibration/fit.yaml -fit_input "$lammps" -output "$OUT/fit_lammps.h5" -fit_yaml "$OUT/lammps.yaml"
  "$BIN" fit cases/calibration/fit.yaml -fit_input "$ours" -output "$OUT/fit_ours.h5" -fit_yaml "$OUT/ours.yaml"
  /usr/bin/python3 cases/calibration/compare.py "$BIN" "$OUT" "$ours" "$lammps"
  exit 0
fi
export OMP_NUM_THREADS=1
START=out/calibration/run_$TH.h5
if [ "$T0" != 200 ]; then
  START=out/calibration/run_${TH}_t$T0.h5
  [ -f out/calibration/base.h5 ] || "$BIN" dem base cases/calibration/chute8.yaml -output out/calibration/base.h5
  [ -f "$START" ] || "$BIN" dem run cases/calibration/chute8.yaml -dem_theta "$TH" -dem_t_end "$T0" \
    -dem_base_file out/calibration/base.h5 -output "$START" -dem_fresh
fi
# data file and deck of our state at t = T0 (bench dem writes them; its own timing is skipped)
"$BIN" bench dem cases/calibration/chute8.yaml -dem_theta "$TH" -dem_bench_start "$START" \
  -dem_bench_steps 10 -dem_bench_repeat 1 -dem_lammps "" -dem_bench_dir "$OUT" -dem_base_file out/calibration/base.h5
# the dumps stripes cg reads (the commands of docs/cg.md, cg::lammps_dump_commands), every 400 steps
sed "s|^run 10$|compute cg_ids all property/local patom1 patom2\n\
compute cg_f all pair/local fx fy fz p1 p2 p3\n\
dump cg_atoms all custom 400 $OUT/dump.txt id type x y z vx vy vz omegax omegay omegaz\n\
dump_modify cg_atoms format float %.17g\n\
dump cg_pairs all local 400 $OUT/pairs.txt c_cg_ids[1] c_cg_ids[2] c_cg_f[1] c_cg_f[2] c_cg_f[3] c_cg_f[4] c_cg_f[5] c_cg_f[6]\n\
dump_modify cg_pairs format float %.17g\nthermo 20000\nrun 208137|" "$OUT/in.dem" > "$OUT/in.cg"
/usr/bin/time -f "%U %S %e" -o "$OUT/lmp.time" lmp -in "$OUT/in.cg" -log "$OUT/log.cg" -screen none
printf 'cg:\n  dump: %s\n  pairs: %s\n  theta: %s\n  timestep: 0.00072067914894076673\n  kernel: gaussian\n  width_z: 0.5\n  block_dt: 10\n' \
  "$OUT/dump.txt" "$OUT/pairs.txt" "$TH" > "$OUT/cg.yaml"
"$BIN" cg "$OUT/cg.yaml" -output "$OUT/cg.h5"
rm -f "$OUT/dump.txt" "$OUT/pairs.txt"  # hundreds of MB of text; cg.h5 holds all the fit needs
"$BIN" fit cases/calibration/fit.yaml -fit_input "$OUT/cg.h5" -output "$OUT/fit_lammps.h5" -fit_yaml "$OUT/lammps.yaml"
"$BIN" fit cases/calibration/fit.yaml -fit_input "cases/calibration/chute_$TH.h5" -output "$OUT/fit_ours.h5" -fit_yaml "$OUT/ours.yaml"
/usr/bin/python3 cases/calibration/compare.py "$BIN" "$OUT" "cases/calibration/chute_$TH.h5" "$OUT/cg.h5"
