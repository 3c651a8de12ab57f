"""Analysis of the calibration study (cases/calibration/study.sh analyse; docs/cg.md, "Calibration study").

For every run of study.sh and for time subsets of the reference, the parameters of calib.py
(linear Phi(I); mean I, mu, phi of the fitted cells; with sigmas) of its first 14 complete blocks
(t = 50-190) and the cost (CPU seconds of `dem run`, particle-steps). A setting passes when every
parameter is within 2 sigma (combined) of the reference and its sigma is at most twice the
reference's (a noisy setting would otherwise pass by its noise alone); `passes_corr` repeats the
test with every sigma times its run's inflation (calib.inflation). Writes study.csv next to this
file and the chart docs/figures/calibration_study.png, and prints the table of docs/cg.md.
Usage: study.py path/to/stripes STUDY_DIR THETA
"""
import csv
import os
import re
import sys

import h5py
import numpy as np

from calib import PARAMS, Cg, chart, inflation, parameters

BIN, DIR, THETA = sys.argv[1], sys.argv[2], sys.argv[3]
HERE = os.path.dirname(os.path.abspath(__file__))
WORK = os.path.join(DIR, "analysis")
os.makedirs(WORK, exist_ok=True)
ARRESTED = 0.01  # mean velocity [sqrt(g d)] below which a chute counts as arrested
NBLOCKS = 14  # complete blocks in t = 50..200 of every run: 140 time units averaged


def cost(name, attrs):
    """Grains (flowing + base), k_n, dt_fraction, dt and CPU seconds of the run `name` of study.sh."""
    log = os.path.join(DIR, f"{name}.t200.log")
    if os.path.exists(log):
        m = re.search(r"dem run: (\d+) grains", open(log).read())
        with h5py.File(os.path.join(DIR, f"{name}_checkpoint.h5"), "r") as f:
            a = f["params"].attrs
            kn, dtf, dt = a["kn"], a["dt_fraction"], a["dt"]
        u, s, _ = open(os.path.join(DIR, f"{name}.t200.time")).read().split()[:3]
        return int(m.group(1)), kn, dtf, dt, float(u) + float(s)
    # the shipped reference (chute_23.h5): make.sh's base (807 grains with its 700 flowing), sampled
    # every 100 steps (chute8.yaml), CPU time not measured
    return 807, 5e4, 0.1, attrs["sample_dt"] / 100, float("nan")


def velocity(path, t_avg):
    """Mean downslope velocity of the flowing grains over the fitted window (/series of the run) and
    the run's error inflation (calib.inflation over its whole fitted window, t = 50-190)."""
    with h5py.File(path, "r") as f:
        t, u = f["series/t"][()], f["series/ux"][()]
    return float(u[(t >= 50) & (t < 50 + t_avg)].mean()), float(inflation(t, u, 50, 50 + 10 * NBLOCKS))


def row(setting, factor, attrs, v, e, t_avg, n_all, kn, dtf, dt, cpu, t_run, u_infl):
    u, infl = u_infl
    return dict(setting=setting, factor=factor, box=attrs["lx"], kn=kn, dt_fraction=dtf, dt=dt, t_avg=t_avg, n_grains=n_all,
                u_mean=u, state="flowing" if u > ARRESTED else "arrested", inflation=infl,
                cpu_s=cpu, particle_steps=n_all * round(t_run / dt),
                **{p: x for p, x in zip(PARAMS, v)}, **{p + "_err": x for p, x in zip(PARAMS, e)})


def verdict(r, ref, corr=""):
    """yes, or why not: arrested, the parameter furthest off, or the parameter whose sigma grew most."""
    if r["state"] != "flowing":
        return "no: arrests"
    far = max(PARAMS, key=lambda p: r[p + "_nsigma" + corr])
    if r[far + "_nsigma" + corr] >= 2:
        return f"no: {far} {r[far + '_nsigma' + corr]:.1f}σ"
    f = r["inflation"] / ref["inflation"] if corr else 1.0
    loose = max(PARAMS, key=lambda p: r[p + "_err"] / ref[p + "_err"])
    ratio = f * r[loose + "_err"] / ref[loose + "_err"]
    return "yes" if ratio <= 2 else f"no: σ of {loose} ×{ratio:.2f}"


def markdown(rows):
    """The table of docs/cg.md ("Calibration study"), printed."""
    print("| setting | box | k_n | dt/t_c | T | ū | particle-steps | CPU [s] | Φ c0 | Φ c1 | mean I | mean μ | mean φ "
          "| max \\|Δ\\|/σ | same | inflation | same, σ × inflation |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    ref = next(r for r in rows if r["factor"] == "reference")
    for r in rows:
        cells = []
        for p, d in zip(PARAMS, (4, 3, 4, 4, 5)):
            cells.append(f"{r[p]:.{d}f} ± {r[p + '_err']:.{d}f}" if r["state"] == "flowing" else "–")
        if r["state"] != "flowing":
            r = dict(r, max_nsigma=float("nan"), max_nsigma_corr=float("nan"))
        print(f"| {r['setting']} | {r['box']:g} | {r['kn']:.3g} | 1/{1 / r['dt_fraction']:.0f} | {r['t_avg']} "
              f"| {r['u_mean']:.2f} | {r['particle_steps']:.3g} | {r['cpu_s']:.0f} | " + " | ".join(cells) +
              f" | {r['max_nsigma']:.1f} | {verdict(r, ref)} | {r['inflation']:.2f} | {r['max_nsigma_corr']:.1f}: "
              f"{verdict(r, ref, '_corr')} |")


def evaluate(name, path, k, setting, factor):
    """The row of the first k complete blocks of the run `name` (file `path`)."""
    cg = Cg(path)
    n_all, kn, dtf, dt, cpu = cost(name, cg.attrs)
    t_run = 200 if k == NBLOCKS else 50 + 10 * k  # the runs go on to t = 200 (a partial block)
    tag = name if name != "ref" and k == NBLOCKS else f"{name}_T{10 * k}"
    v, e = parameters(BIN, WORK, tag, cg, cg.full[:k])
    return row(setting, factor, cg.attrs, v, e, 10 * k, n_all, kn, dtf, dt, cpu * t_run / 200, t_run,
               velocity(path, 10 * k))


def judge(rows):
    """|Δ|/σ and the verdict of every row against the reference: with the block errors (`passes`, the
    rule fixed before the runs) and with each run's errors times its inflation (`passes_corr`)."""
    ref = next(r for r in rows if r["factor"] == "reference")
    for corr in ("", "_corr"):
        for r in rows:
            f, fr = (r["inflation"], ref["inflation"]) if corr else (1.0, 1.0)
            worst, precise = 0.0, True
            for p in PARAMS:
                e, er = f * r[p + "_err"], fr * ref[p + "_err"]
                z = abs(r[p] - ref[p]) / np.hypot(e, er) if r is not ref else 0.0
                r[p + "_nsigma" + corr] = z
                worst = max(worst, z)
                precise &= e <= 2 * er
            r["max_nsigma" + corr] = worst
            r["passes" + corr] = int(worst < 2 and precise and r["state"] == "flowing")


def main():
    finished = sorted(n[:-len(".t200.time")] for n in os.listdir(DIR) if n.endswith(".t200.time"))
    shipped = os.path.join(HERE, f"chute_{THETA}.h5")
    ref_file = os.path.join(DIR, "ref.h5") if "ref" in finished else shipped
    if ref_file != shipped:
        same = np.array_equal(Cg(ref_file).bs, Cg(shipped).bs)
        print(f"the reference run's block sums {'equal' if same else 'DIFFER FROM'} those of {shipped}")
    # time subsets of the reference: its first k complete blocks after t = 50 (the jackknife needs 3 left)
    rows = [evaluate("ref", ref_file, k, "reference" if k == NBLOCKS else f"T{10 * k}",
                     "reference" if k == NBLOCKS else "averaging") for k in (4, 5, 7, 10, NBLOCKS)]
    rows += sorted((evaluate(n, os.path.join(DIR, n + ".h5"), NBLOCKS, n, re.match(r"[a-z]+", n).group(0))
                    for n in finished if n != "ref"), key=lambda r: (r["factor"], r["particle_steps"], r["setting"]))
    judge(rows)
    # the two savings together: the cheapest passing run, averaged only as long as the shortest passing T
    t_ok = [r["t_avg"] for r in rows if r["factor"] == "averaging" and r["passes"]]
    runs_ok = [r for r in rows if r["factor"] not in ("reference", "averaging") and r["passes"]]  # a priori rule
    if t_ok and runs_ok:
        best = min(runs_ok, key=lambda r: r["particle_steps"])
        rows.append(evaluate(best["setting"], os.path.join(DIR, best["setting"] + ".h5"), min(t_ok) // 10,
                             f"{best['setting']}+T{min(t_ok)}", "combined"))
        judge(rows)
    keys = list(rows[0].keys())
    with open(os.path.join(HERE, "study.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys)
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{r[k]:.6g}" if isinstance(r[k], float) else r[k]) for k in keys})
    chart(rows, THETA, os.path.join(HERE, "..", "..", "docs", "figures", "calibration_study.png"))
    markdown(rows)
    for r in rows:
        print(f"{r['setting']:9s} u {r['u_mean']:.3f} cost {r['particle_steps']:.3g} ({r['cpu_s']:.0f} s) " +
              " ".join(f"{p} {r[p]:.4g}+-{r[p + '_err']:.2g} ({r[p + '_nsigma']:.1f})" for p in PARAMS) +
              f" pass {r['passes']}")


main()
