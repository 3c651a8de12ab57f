#!/bin/sh
# The rheology of the DEM's striped state (docs/stripes_dem.md, "The rheology of the striped state"):
# `stripes fit` over a late window of two sweep runs (their run files are not shipped: make them with
# cases/stripes/make.sh, ~20 MB each), then the case files t36_w120.yaml / t34.yaml take the rheology
# blocks written here (copied by hand below their header), and cases/onset/make.sh runs their onsets.
# Usage: cases/stripes/striped_fit/make.sh RUNDIR [path/to/stripes]   (from the repository root)
set -e
RUNS=${1:?run folder of cases/stripes/make.sh}
BIN=${2:-build/bin/stripes}
D=cases/stripes/striped_fit
printf "fit:\n  exclude_base: 2\n  exclude_top: 2\n" > /tmp/striped_fit.yaml
"$BIN" fit /tmp/striped_fit.yaml -fit_input "$RUNS/t36_w120_kn6e5.h5" -fit_t_from 230 -fit_t_to 280 -fit_mu_law poly \
  -fit_bootstrap 100 -output /tmp/striped_t36_w120_fit.h5 -fit_yaml $D/t36_w120_rheology.yaml
"$BIN" fit /tmp/striped_fit.yaml -fit_input "$RUNS/t34_kn5e5.h5" -fit_t_from 250 -fit_t_to 300 -fit_mu_law poly \
  -fit_bootstrap 100 -output /tmp/striped_t34_fit.h5 -fit_yaml $D/t34_rheology.yaml
