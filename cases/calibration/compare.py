"""Ours against LAMMPS at one angle (cases/calibration/compare_lammps.sh; docs/cg.md, "Our DEM and
LAMMPS"): the parameters of calib.py from all complete blocks of both /cg groups, and every law of
the two `stripes fit` outputs, each with |difference| / combined sigma. Writes compare.csv in OUT.
Usage: compare.py path/to/stripes OUT ours_cg.h5 lammps_cg.h5   (OUT holds fit_ours.h5, fit_lammps.h5)
With comma-separated lists of /cg files (several angles fitted together) only the laws of the two
fits are compared (the means of calib.py are per chute).
"""
import csv
import os
import sys

import h5py
import numpy as np

from calib import PARAMS, Cg, parameters

BIN, OUT, OURS, LAMMPS = sys.argv[1:5]
rows = []
single = "," not in OURS
if single:
    both = [Cg(p) for p in (OURS, LAMMPS)]
    (v1, e1), (v2, e2) = (parameters(BIN, OUT, tag, cg, cg.full) for tag, cg in zip(("ours", "lammps"), both))
    for k, p in enumerate(PARAMS):
        rows.append((p, v1[k], e1[k], v2[k], e2[k]))
fits = [h5py.File(os.path.join(OUT, f), "r") for f in ("fit_ours.h5", "fit_lammps.h5")]
for law in ("phi_poly2", "mu_poly3") if single else ("phi_poly1", "phi_poly2", "mu_poly3", "mu_jop"):
    q = [f[f"fit/{law}/q"][()] for f in fits]
    s = [np.sqrt(np.diag(f[f"fit/{law}/cov"][()].reshape(len(q[0]), -1))) for f in fits]
    for k in range(len(q[0])):
        rows.append((f"{law}_c{k}", q[0][k], s[0][k], q[1][k], s[1][k]))
with open(os.path.join(OUT, "compare.csv"), "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["parameter", "ours", "ours_err", "lammps", "lammps_err", "nsigma"])
    for name, a, da, b, db in rows:
        z = abs(a - b) / np.hypot(da, db)
        w.writerow([name] + [f"{x:.6g}" for x in (a, da, b, db, z)])
        print(f"{name:12s} ours {a:.5g} +- {da:.2g}   lammps {b:.5g} +- {db:.2g}   |d|/sigma {z:.2f}")
for name, f in zip(("ours", "lammps"), fits):
    a = f["fit/mu_poly3"].attrs
    print(f"{name}: {a['cells']} cells, I {a['I_min']:.3g}-{a['I_max']:.3g}, chi2/dof mu cubic {a['chi2_dof']:.3g}")
