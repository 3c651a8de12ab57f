#!/bin/sh
# Rebuilds the onset data of this folder (docs/onset.md, notebooks/onset.ipynb): the jop2006 onset at
# h = 20 with its branch scan and oblique check, the neutral curve theta_c(h), the switch-off runs
# (dilatancy slope, mu_b, model I, the non-monotonic prl2009 law) and the DEM-fitted rheology's
# prediction (prediction.csv, written by prediction.py from the results and the refusals). Cost: 3.6 CPU minutes in all (one core,
# 2026-12-16; 7.7 min wall on the shared 2-core machine).
# The surface-regularisation runs (jop_pmin*.h5) add 21 CPU minutes (2026-12-16, same machine, 43 min wall).
# 2026-12-20 (issue 17, certified verdicts, ladder to 134): jop_h20, jop_mub1 and jop_slope02 regenerated with
# the lines below (411, 99 and 112 s wall, two jobs on the 2-core machine), and prediction.csv; the P_0,
# neutral-curve, model I and striped-state files were not rerun (they are the 2026-12-16 code's).
# 2026-12-20, second stop (model C's top closure of phi, the same-side sign rule): jop_h20 (default range,
# 266 s wall), jop_mub1 (default range, 85 s), jop_slope02, striped_t36_w120, striped_t34 and prediction.csv
# regenerated; the P_0, neutral-curve and model I files were not rerun (older code's).
# 2026-12-20, third stop (the base state in the frame of its surface, the families): jop_h20 (974 s wall,
# heavily loaded machine), jop_h20_stationary (669 s), jop_h20_oscillatory (42 s), jop_mub1 (368 s),
# jop_slope02, striped_t36_w120, striped_t34 (375 s) and prediction.csv regenerated (out/onset18/ of that
# stop); the P_0, neutral-curve and model I files were not rerun (older code's).
# Usage: cases/onset/make.sh [path/to/stripes]   (from the repository root)
set -e
BIN=${1:-build/bin/stripes}
D=cases/onset
export OMP_NUM_THREADS=1
# The known case: jop2006 model C, Phi = 0.65 - 0.3 I, mu_b = 0, h = 20.
JOP="cases/jop2006.yaml -flow_depth 20 -rheology_phi_max 0.65 -rheology_phi_slope 0.3"
"$BIN" onset $JOP -output $D/jop_h20.h5   # the default range (25-32 deg, capped where steady flow ends)
# Each branch certified on its own (issue 17): the stationary (real) and the oscillatory (complex) family.
"$BIN" onset $JOP -onset_family stationary -onset_branches 0 -onset_oblique_kx 0.2 -output $D/jop_h20_stationary.h5
"$BIN" onset $JOP -onset_family oscillatory -onset_k_min 0.02 -onset_branches 0 -onset_oblique_kx 0.2 \
  -output $D/jop_h20_oscillatory.h5
# Neutral curve: the whole search at each depth (no branch scan).
"$BIN" onset $JOP -onset_theta_min 27 -onset_theta_max 30.8 -onset_branches 0 -onset_oblique_kx 0.2 \
  -onset_depths 10,15,30 -output $D/jop_neutral.h5
# Switch-off: the dilatancy slope, mu_b.
"$BIN" onset $JOP -rheology_phi_slope 0.2 -onset_theta_min 29.5 -onset_theta_max 31.5 -onset_oblique_kx 0.2 \
  -output $D/jop_slope02.h5
"$BIN" onset $JOP -rheology_mu_b 1.0 -onset_branches 0 -onset_oblique_kx 0.2 -output $D/jop_mub1.h5
# Surface regularisation: the minimum confining pressure P_0 (docs/model.md §2.1; linear depth map, the
# default with P_0 > 0, and degrees up to 140 for the thin surface layer). docs/onset.md, "Surface regularisation".
REG="-column_map linear -onset_max_degree 140 -onset_oblique_kx 0.2"
for p in 0.01 0.03 0.1; do
  "$BIN" onset $JOP $REG -rheology_p_min $p -onset_theta_min 29 -onset_theta_max 30.8 -output $D/jop_pmin$p.h5
done
"$BIN" onset $JOP $REG -rheology_p_min 0.3 -onset_theta_min 29.5 -onset_theta_max 30.8 -output $D/jop_pmin0.3.h5
"$BIN" onset $JOP $REG -rheology_p_min 0.3 -rheology_mu_b 1 -onset_theta_min 29.5 -onset_theta_max 30.8 \
  -output $D/jop_pmin0.3_mub1.h5
# Model I: no onset (docs/model.md §12): the growth rate on a (theta, k) grid.
for th in 22 25 28 30; do
  "$BIN" dispersion $JOP -flow_model I -flow_theta $th -dispersion_k_min 0.05 -dispersion_k_max 10 \
    -dispersion_k_num 12 -output $D/modelI_$th.h5
done
# The DEM-fitted rheology (cases/calibration): steady flows exist only below its turnover (25.7 deg).
"$BIN" onset cases/calibration/dem_fitted.yaml -onset_theta_min 22.5 -onset_theta_max 25.6 -onset_branches 0 \
  -output $D/dem_fitted.h5 || echo "dem_fitted: no onset (exit $?)"
# The prl2009 placeholder (cubic mu, quadratic Phi), rising branch: no onset in the range (exit 3).
"$BIN" onset cases/prl2009.yaml -onset_theta_min 30 -onset_theta_max 38.5 -onset_branches 0 -onset_oblique_kx 0.2 \
  -output out/prl2009_onset.h5 || echo "prl2009: no onset in [30, 38.5] deg (exit $?)"
# The rheology of our DEM's striped state (cases/stripes/striped_fit/, docs/stripes_dem.md): its onset
# lies within 0.1 deg of the angle where tan(theta) reaches the top of its mu(I) (about 35 CPU s each).
"$BIN" onset cases/stripes/striped_fit/t36_w120.yaml -onset_theta_min 31 -onset_theta_max 32.3 -onset_k_min 0.005 \
  -output $D/striped_t36_w120.h5
"$BIN" onset cases/stripes/striped_fit/t34.yaml -onset_theta_min 31.5 -onset_theta_max 33.0 -onset_k_min 0.005 \
  -output $D/striped_t34.h5
# The continuum rows of the validation table, from the files above and the refusals.
/usr/bin/python3 $D/prediction.py "$BIN"
