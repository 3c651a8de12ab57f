#!/usr/bin/python3
"""Writes cases/onset/prediction.csv, the continuum rows of the validation table (README,
notebooks/validation.ipynb), from `stripes onset` itself: its HDF5 result where an onset exists, its
one-line refusal (exit 3) where none does, and `stripes base` at 37 deg for the growth rate there.

usage: cases/onset/prediction.py [path/to/stripes]   (from the repository root; ~3 CPU minutes)
"""
import csv
import os
import subprocess
import sys

import h5py
import numpy as np

BIN = sys.argv[1] if len(sys.argv) > 1 else "build/bin/stripes"
D = "cases/onset"
JOP = "cases/jop2006.yaml -flow_depth 20 -rheology_phi_max 0.65 -rheology_phi_slope"
# name, the table's label, case and options, depth [d], onset range [deg], onset file (made by make.sh;
# reused when present)
STRIPED = "cases/stripes/striped_fit/"
ROWS = [
    ("dem_fitted", "DEM-fitted rheology (uniform chutes, 22–25°)", "cases/calibration/dem_fitted.yaml", 10.6,
     (22.5, 25.6), None),
    ("striped_t36_w120", "rheology of our DEM's striped state (36°, 8 × 120.15, t 230–280)",
     STRIPED + "t36_w120.yaml", 24, (31, 32.3), "striped_t36_w120.h5"),
    ("striped_t34", "rheology of our DEM's striped state (34°, 8 × 60.075, t 250–300)",
     STRIPED + "t34.yaml", 22.4, (31.5, 33.0), "striped_t34.h5"),
    ("jop2006_phi0.3", "jop2006_phi0.3 (not fitted)", JOP + " 0.3", 20, (29, 30.8), "jop_h20.h5"),
    ("jop2006_phi0.2", "jop2006_phi0.2 (not fitted)", JOP + " 0.2", 20, (29.5, 31.5), "jop_slope02.h5"),
    ("jop2006_phi0.3_mub1", "jop2006_phi0.3_mub1 (not fitted)", JOP + " 0.3 -rheology_mu_b 1", 20, (27, 30.8),
     "jop_mub1.h5"),
    # the surface regularisation (docs/onset.md): a minimum confining pressure P_0 = 0.3 rho_s g d
    ("jop2006_phi0.3_pmin0.3_mub1", "jop2006_phi0.3_mub1, P₀ = 0.3 ρ_s g d (not fitted)",
     JOP + " 0.3 -rheology_mu_b 1 -rheology_p_min 0.3 -column_map linear", 20, (29.5, 30.8), "jop_pmin0.3_mub1.h5"),
]
ENV = dict(os.environ, OMP_NUM_THREADS="1")


def stripes(*args):
    r = subprocess.run([BIN, *args], capture_output=True, text=True, env=ENV)
    return r.returncode, (r.stderr.strip().splitlines() or [""])[-1].removeprefix("stripes: ")


def onset(name, case, lo_hi, fname):
    path = os.path.join(D, fname) if fname else f"/tmp/prediction_{name}.h5"
    if not (fname and os.path.exists(path)):
        rc, msg = stripes("onset", *case.split(), "-onset_theta_min", str(lo_hi[0]), "-onset_theta_max", str(lo_hi[1]),
                          "-onset_k_min", "0.005", "-output", path)
        if rc == 3:
            return None, msg
        assert rc == 0, (name, rc, msg)
    with h5py.File(path, "r") as f:
        a = f["/onset"].attrs
        c = f["/onset/curve"]
        i = int(np.argmin(abs(c["k"][()] - a["k_c"])))
        # the first branch: oscillatory when its eigenvalue at (theta_c, k_c) has Im sigma != 0;
        # surface when most of its velocity norm lives within surface_depth of the surface
        if "branches" in f["/onset"] and len(f["/onset/branches/theta_c"][()]):
            b = f["/onset/branches"]
            j = int(np.argmin(b["theta_c"][()]))
            osc, top = bool(b["oscillatory"][j]), b["top_fraction_velocity"][j]
        else:
            osc, top = c["frequency"][i] != 0, a["top_fraction_velocity"]
        kind = ("oscillatory" if osc else "stationary") + (" surface mode" if top > 0.5 else " bulk mode")
        wp = "no" if f["/onset/oblique"].attrs["verdict"].decode() == "ill-posed" else "yes"
        # The short-wave tail (model C, P0 = 0; docs/model.md §15): where its neutral angle theta_inf lies
        # at or below the k-range's certified unstable end, the onset over all k is theta_inf, approached
        # as k -> infinity (the k-range's theta_c, a root estimate inside the bracket, may fall either side).
        tinf = a["theta_inf"] if "theta_inf" in a else float("nan")
        if np.isfinite(tinf) and tinf <= a["bracket_hi"]:
            return dict(theta_c=tinf, k_c=float("inf"), lam=float("nan"),
                        kind="stationary surface mode, k_c → ∞ (short-wave limit)", wp=wp), ""
        return dict(theta_c=a["theta_c"], k_c=a["k_c"], lam=a["lambda_c_over_h"], kind=kind, wp=wp), ""


def main():
    out = []
    for name, label, case, h, lo_hi, fname in ROWS:
        r, why = onset(name, case, lo_hi, fname)
        rc37, msg37 = stripes("base", *case.split(), "-flow_theta", "37", "-output", f"/tmp/prediction_{name}_37.h5")
        note37 = "" if rc37 == 0 else f"at 37 deg {msg37}"
        assert rc37 != 0, "a steady flow at 37 deg: add its dispersion here"
        row = dict(case=name, label=label, case_file=case, depth_d=h)
        if r is None:
            row.update(theta_c_deg="NaN", k_c_per_d="NaN", lambda_c_over_h="NaN", sigma_at_37deg="NaN",
                       first_branch="none", well_posed_3d="", note=f"{why}; {note37}")
        else:
            row.update(theta_c_deg=f"{r['theta_c']:.4f}", k_c_per_d=f"{r['k_c']:.4g}", lambda_c_over_h=f"{r['lam']:.3g}",
                       sigma_at_37deg="NaN", first_branch=r["kind"], well_posed_3d=r["wp"], note=note37)
        out.append(row)
        print(name, row["theta_c_deg"], row["first_branch"], row["note"])
    with open(os.path.join(D, "prediction.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, list(out[0].keys()), lineterminator="\n")
        w.writeheader()
        w.writerows(out)
    print("wrote", os.path.join(D, "prediction.csv"))


if __name__ == "__main__":
    main()
