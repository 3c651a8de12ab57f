"""Analysis of the calibration study (cases/calibration/study.sh analyse; docs/cg.md, "Calibration study").

For every run of study.sh and for time subsets of the reference, the parameters of calib.py
(linear Phi(I); mean I, mu, phi of the fitted cells; with sigmas) of its first 14 complete blocks
(t = 50-190) and the cost (CPU seconds of `dem run`, particle-steps). A setting passes when every parameter is
within 2 sigma (combined) of the reference and its sigma is at most twice the reference's (a noisy
setting would otherwise pass by its noise alone). Writes study.csv next to this file and the chart docs/figures/calibration_study.png.
Usage: study.py path/to/stripes STUDY_DIR THETA
"""
import csv
import os
import re
import sys

import h5py
import numpy as np

from calib import PARAMS, Cg, parameters

BIN, DIR, THETA = sys.argv[1], sys.argv[2], sys.argv[3]
HERE = os.path.dirname(os.path.abspath(__file__))
WORK = os.path.join(DIR, "analysis")
os.makedirs(WORK, exist_ok=True)
NBLOCKS = 14  # complete blocks in t = 50..200 of every run: 140 time units averaged


def cost(name, attrs):
    """Grains (flowing + base), time step and CPU seconds of the run `name` of study.sh."""
    log = os.path.join(DIR, f"{name}.t200.log")
    if os.path.exists(log):
        m = re.search(r"dem run: (\d+) grains .* dt ([0-9.e+-]+);", open(log).read())
        with h5py.File(os.path.join(DIR, f"{name}_checkpoint.h5"), "r") as f:
            dt = f["params"].attrs["dt"]
        u, s, _ = open(os.path.join(DIR, f"{name}.t200.time")).read().split()[:3]
        return int(m.group(1)), dt, float(u) + float(s)
    # the shipped reference (chute_23.h5): make.sh's base (807 grains with its 700 flowing), sampled
    # every 100 steps (chute8.yaml), CPU time not measured
    return 807, attrs["sample_dt"] / 100, float("nan")


def row(setting, factor, attrs, v, e, t_avg, n_all, dt, cpu, t_run):
    return dict(setting=setting, factor=factor, box=attrs["lx"], dt=dt, t_avg=t_avg, n_grains=n_all,
                cpu_s=cpu, particle_steps=n_all * round(t_run / dt),
                **{p: x for p, x in zip(PARAMS, v)}, **{p + "_err": x for p, x in zip(PARAMS, e)})


def main():
    finished = sorted(n[:-len(".t200.time")] for n in os.listdir(DIR) if n.endswith(".t200.time"))
    ref_file = os.path.join(DIR, "ref.h5") if "ref" in finished else os.path.join(HERE, f"chute_{THETA}.h5")
    runs = [("ref", ref_file)] + [(n, os.path.join(DIR, n + ".h5")) for n in finished if n != "ref"]
    rows = []
    for name, path in runs:
        cg = Cg(path)
        attrs, full = cg.attrs, cg.full
        n_all, dt, cpu = cost(name, attrs)
        if name == "ref":
            # time subsets: the first k complete blocks after t = 50; cost: the run up to their end
            for k in (4, 5, 7, 10, NBLOCKS):  # the jackknife needs 3 blocks left
                v, e = parameters(BIN, WORK, f"ref_T{10 * k}", cg, full[:k])
                t_run = 50 + 10 * k
                rows.append(row("reference" if k == NBLOCKS else f"T{10 * k}",
                                "reference" if k == NBLOCKS else "averaging", attrs, v, e, 10 * k, n_all, dt,
                                cpu * t_run / 200, t_run))
            continue
        v, e = parameters(BIN, WORK, name, cg, full[:NBLOCKS])
        rows.append(row(name, name.rstrip("0123456789."), attrs, v, e, 10 * min(NBLOCKS, len(full)), n_all, dt,
                        cpu, 200))
    ref = next(r for r in rows if r["factor"] == "reference")
    for r in rows:
        worst, precise = 0.0, True
        for p in PARAMS:
            z = abs(r[p] - ref[p]) / np.hypot(r[p + "_err"], ref[p + "_err"]) if r is not ref else 0.0
            r[p + "_nsigma"] = z
            worst = max(worst, z)
            precise &= r[p + "_err"] <= 2 * ref[p + "_err"]
        r["max_nsigma"] = worst
        r["passes"] = int(worst < 2 and precise)
    keys = list(rows[0].keys())
    with open(os.path.join(HERE, "study.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{r[k]:.6g}" if isinstance(r[k], float) else r[k]) for k in keys})
    chart(rows, os.path.join(HERE, "..", "..", "docs", "figures", "calibration_study.png"))
    for r in rows:
        print(f"{r['setting']:9s} cost {r['particle_steps']:.3g} ({r['cpu_s']:.0f} s) " +
              " ".join(f"{p} {r[p]:.4g}+-{r[p + '_err']:.2g} ({r[p + '_nsigma']:.1f})" for p in PARAMS) +
              f" pass {r['passes']}")


def chart(rows, path):
    """Fitted parameters against cost: the DEM's speed-against-accuracy chart."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    ref = next(r for r in rows if r["factor"] == "reference")
    labels = {"phi_c0": r"$\Phi$ linear: $c_0$", "phi_c1": r"$\Phi$ linear: $c_1$",
              "I_mean": r"mean $I$ (fitted cells)", "mu_mean": r"mean $\mu$", "phi_mean": r"mean $\phi$"}
    style = {"reference": ("k", "*"), "averaging": ("tab:gray", "o"), "box": ("tab:blue", "s"),
             "kn": ("tab:red", "^"), "dt": ("tab:green", "D")}
    fig, axes = plt.subplots(1, len(PARAMS), figsize=(3.2 * len(PARAMS), 3.4), constrained_layout=True)
    for ax, p in zip(axes, PARAMS):
        ax.axhspan(ref[p] - 2 * ref[p + "_err"], ref[p] + 2 * ref[p + "_err"], color="0.9")
        for fac, (col, mk) in style.items():
            sel = [r for r in rows if r["factor"] == fac]
            if not sel:
                continue
            ax.errorbar([r["particle_steps"] for r in sel], [r[p] for r in sel], [r[p + "_err"] for r in sel],
                        fmt=mk, color=col, ms=5, capsize=2, label=fac, mfc=col if fac == "reference" else "none")
            for r in sel:
                if fac != "reference":
                    ax.annotate(r["setting"], (r["particle_steps"], r[p]), fontsize=6, xytext=(3, 2),
                                textcoords="offset points")
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("cost [particle-steps]")
        ax.set_title(labels[p], fontsize=9)
    axes[0].legend(fontsize=7)
    fig.suptitle(f"{THETA} deg chute, one factor at a time from the reference (band: reference $\\pm 2\\sigma$)",
                 fontsize=9)
    fig.savefig(path, dpi=110)


main()
