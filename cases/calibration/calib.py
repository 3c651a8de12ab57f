"""Fitted parameters of chosen time blocks of a /cg group, with uncertainties (cases/calibration/
study.py and compare.py; docs/cg.md, "Calibration study"). One chute is one angle, so its mu is known
at one I-range only: the parameters are the linear Phi(I) of `stripes fit` (phi_c0, phi_c1, with its
block-bootstrap sigma) and the means over the fitted cells of I, mu and phi (the chute's point on
mu(I) and Phi(I); sigma by a block jackknife, each leave-one-out set fitted again).
"""
import hashlib
import json
import os
import subprocess

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
PARAMS = ["phi_c0", "phi_c1", "I_mean", "mu_mean", "phi_mean"]


class Cg:
    """The block sums of a /cg group; `full` lists its complete blocks."""

    def __init__(self, path):
        with h5py.File(path, "r") as f:
            g = f["cg"]
            self.attrs = {k: g.attrs[k] for k in g.attrs}
            self.bs, self.bn = g["block_sums"][()], g["block_samples"][()]
        cells = int(self.attrs["nz"]) * int(self.attrs["ny"])
        self.shape = (cells, self.bs.shape[1] // cells)
        self.full = np.flatnonzero(self.bn == int(self.attrs["block"]))

    def write_subset(self, path, pick):
        """A /cg group of the blocks `pick` only: sums and sample counts are the blocks' sums."""
        with h5py.File(path, "w") as f:
            g = f.create_group("cg")
            for k, v in self.attrs.items():
                g.attrs[k] = v
            g["sum"] = self.bs[pick].sum(axis=0).reshape(self.shape)
            g["sum_sq"] = np.zeros(self.shape)  # not used by the fit (single-sample variances)
            g["samples"] = np.array([self.bn[pick].sum()], dtype=np.int64)
            g["block_sums"] = self.bs[pick]
            g["block_samples"] = self.bn[pick].astype(np.int64)


def inflation(t, u, t0, t1, block=10.0):
    """How much blocks of `block` time units underestimate the standard error of the mean of the
    series u(t) over [t0, t1): the error from its integrated autocorrelation time (summed up to the
    first zero of the autocorrelation) over the error from the spread of the block means; at least 1.
    The flow's slow collective fluctuations (the mean velocity) set it; it is applied to all the
    parameters of a run."""
    x = u[(t >= t0) & (t < t1)]
    dt = float(np.median(np.diff(t)))
    x = x - x.mean()
    n = len(x)
    c = np.array([np.dot(x[:n - k], x[k:]) / (n - k) for k in range(n // 3)]) / x.var()
    first_zero = int(np.argmax(c < 0)) if (c < 0).any() else len(c)
    tau = dt * (0.5 + c[1:first_zero].sum())
    m = int(round(block / dt))
    b = x[: n // m * m].reshape(-1, m).mean(axis=1)
    return max(1.0, np.sqrt(x.var() * 2 * tau / (n * dt)) / (b.std(ddof=1) / np.sqrt(len(b))))


def fit(stripes, path, bootstrap):
    out = path[:-3] + "_fit.h5"
    subprocess.run([stripes, "fit", os.path.join(HERE, "fit.yaml"), "-fit_input", path, "-output", out,
                    "-fit_yaml", path[:-3] + "_fit.yaml", "-fit_bootstrap", str(bootstrap)],
                   check=True, stdout=subprocess.DEVNULL)
    with h5py.File(out, "r") as f:
        q, cov = f["fit/phi_poly1/q"][()], f["fit/phi_poly1/cov"][()]
        c = f["fit/cells"]
        sel = (c["selected"][()] != 0) & (c["valid"][()] != 0)
        means = [c[k][()][sel].mean() for k in ("I", "mu", "phi")]
    return q, np.sqrt(np.diag(np.asarray(cov).reshape(2, 2))), means


def parameters(stripes, work, tag, cg, pick):
    """Values and sigmas of PARAMS from the blocks `pick` of `cg` (files under `work`, named `tag`)."""
    key = hashlib.sha1(cg.bs[pick].tobytes()).hexdigest()  # reuse an earlier analysis of the same blocks
    memo = os.path.join(work, tag + ".json")
    if os.path.exists(memo) and json.load(open(memo))["key"] == key:
        return json.load(open(memo))["result"]
    path = os.path.join(work, tag + ".h5")
    cg.write_subset(path, pick)
    q, dq, means = fit(stripes, path, 200)
    jack = []
    for k in range(len(pick)):
        p = os.path.join(work, f"{tag}_jk{k}.h5")
        cg.write_subset(p, np.delete(pick, k))
        jack.append(fit(stripes, p, 2)[2])  # its bootstrap is not used
        for ext in (".h5", "_fit.h5", "_fit.yaml"):
            os.remove(p[:-3] + ext)
    jack = np.array(jack)
    n = len(pick)
    djack = np.sqrt((n - 1) / n * ((jack - jack.mean(axis=0)) ** 2).sum(axis=0))
    result = [[float(x) for x in list(q) + list(means)], [float(x) for x in list(dq) + list(djack)]]
    json.dump({"key": key, "result": result}, open(memo, "w"))
    return result


def chart(rows, theta, path):
    """Fitted parameters against cost (rows of study.csv): the DEM's speed-against-accuracy chart."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker
    ref = next(r for r in rows if r["factor"] == "reference")
    def off(r):  # arrested, or in another flow state (more than 50 % off the reference's I)
        return r["state"] != "flowing" or abs(r["I_mean"] / ref["I_mean"] - 1) > 0.5
    hidden = [f"{r['setting']} ({r['state'] if r['state'] != 'flowing' else 'I = %.2f' % r['I_mean']})"
              for r in rows if off(r)]
    rows = [r for r in rows if not off(r)]
    labels = {"phi_c0": r"$\Phi$ linear: $c_0$", "phi_c1": r"$\Phi$ linear: $c_1$",
              "I_mean": r"mean $I$ (fitted cells)", "mu_mean": r"mean $\mu$", "phi_mean": r"mean $\phi$"}
    style = {"reference": ("k", "*"), "averaging": ("tab:gray", "o"), "box": ("tab:blue", "s"),
             "kn": ("tab:red", "^"), "dt": ("tab:green", "D"), "combined": ("tab:purple", "P")}
    fig, axes = plt.subplots(2, 3, figsize=(11, 6.6), constrained_layout=True)
    axes = axes.ravel()
    for ax, p in zip(axes, PARAMS):
        big = 2 * ref[p + "_err"] * ref["inflation"]
        ax.axhspan(ref[p] - big, ref[p] + big, color="0.93")
        ax.axhspan(ref[p] - 2 * ref[p + "_err"], ref[p] + 2 * ref[p + "_err"], color="0.84")
        for fac, (col, mk) in style.items():
            sel = [r for r in rows if r["factor"] == fac]
            if not sel:
                continue
            x, y = [r["particle_steps"] for r in sel], [r[p] for r in sel]
            ax.errorbar(x, y, [r[p + "_err"] * r["inflation"] for r in sel], fmt="none", color=col, alpha=0.35, lw=3)
            ax.errorbar(x, y, [r[p + "_err"] for r in sel], fmt=mk, color=col, ms=5, capsize=2, label=fac,
                        mfc=col if fac == "reference" else "none")
            for r in sel:
                if fac != "reference":
                    ax.annotate(r["setting"], (r["particle_steps"], r[p]), fontsize=6, xytext=(3, 2),
                                textcoords="offset points")
        ax.set_xscale("log")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ticks = [x for x in (5e7, 1e8, 2e8, 5e8, 1e9, 2e9) if
                 min(r["particle_steps"] for r in rows) / 1.5 < x < max(r["particle_steps"] for r in rows) * 1.5]
        ax.set_xticks(ticks, [f"{x:.0e}".replace("e+0", "e") for x in ticks])
        ax.set_xlabel("cost [particle-steps]")
        ax.set_title(labels[p], fontsize=9)
    axes[-1].axis("off")
    axes[-1].legend(*axes[0].get_legend_handles_labels(), fontsize=8, loc="center",
                    title="not drawn: " + ", ".join(hidden) if hidden else None, title_fontsize=8)
    fig.suptitle(f"{theta} deg chute, one factor at a time from the reference\n"
                 r"(bands: reference $\pm 2\sigma$, pale $\pm 2\sigma\times$inflation; "
                 r"bars: $\sigma$, pale $\sigma\times$inflation)", fontsize=10)
    fig.savefig(path, dpi=110)
