#!/bin/sh
# Rebuilds the calibration data of this folder (docs/cg.md, "Fitting"): the base, one uniform chute
# per angle coarse-grained during the run, the /cg groups copied into chute_<angle>.h5 (fields, no
# particles), and the fitted rheology. Cost: about 2 CPU minutes per angle (one core, 2026-12-16);
# the 23 deg run measured 43 CPU s (2.24e8 particle-steps; study.sh, shared 2-core VM).
# Shipped: chute_22.h5 and chute_24.h5 were made by these commands; chute_23.h5 and chute_25.h5 by
# the same option values given as cases/dem_tiny.yaml -dem_lx 8 -dem_ly 8 -dem_n 700 ... (their
# provenance attributes), with the identical base; rerunning this script reproduces all four /cg
# groups bit for bit (checked 2026-12-16).
# Usage: cases/calibration/make.sh [path/to/stripes]   (from the repository root)
set -e
BIN=${1:-build/bin/stripes}
OUT=out/calibration
mkdir -p "$OUT"
export OMP_NUM_THREADS=1
"$BIN" dem base cases/calibration/chute8.yaml -output "$OUT/base.h5"
for th in 22 23 24 25; do
  "$BIN" dem run cases/calibration/chute8.yaml -dem_theta $th -dem_base_file "$OUT/base.h5" \
    -output "$OUT/run_$th.h5" -dem_fresh
  /usr/bin/python3 - "$OUT/run_$th.h5" "cases/calibration/chute_$th.h5" <<'PY'
import sys, h5py
with h5py.File(sys.argv[1], "r") as src, h5py.File(sys.argv[2], "w") as dst:
    for k in src.attrs:  # the same (fixed-length) string types as written
        dst.attrs.create(k, src.attrs[k], dtype=src.attrs.get_id(k).dtype)
    src.copy("/cg", dst)
    src.copy("/series", dst)
PY
done
inputs=$(ls cases/calibration/chute_*.h5 | tr '\n' ',' | sed 's/,$//')
"$BIN" fit cases/calibration/fit.yaml -fit_input "$inputs" -output "$OUT/fit.h5" \
  -fit_yaml cases/calibration/rheology.yaml
