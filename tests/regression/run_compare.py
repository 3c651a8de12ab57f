#!/usr/bin/python3
"""Regression and parallel-consistency checks of `stripes dispersion` (CSV against CSV).

usage: run_compare.py reference <stripes> <case> <model> <reference.csv>
       run_compare.py mpi <stripes> <case> <model>
       run_compare.py regenerate <stripes> <case> <model> <reference.csv>   (after a deliberate change;
           say why in the commit)
"""
import csv
import os
import subprocess
import sys
import tempfile


def run(cmd):
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1",
               OMPI_MCA_rmaps_base_oversubscribe="1")
    r = subprocess.run(cmd, capture_output=True, text=True, env=env)
    if r.returncode != 0:
        print(r.stdout, r.stderr)
        sys.exit(f"command failed ({r.returncode}): {' '.join(cmd)}")
    return r.stdout


def read(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def sweep(prefix, stripes, case, model, tmp, name):
    out = os.path.join(tmp, name)
    run(prefix + [stripes, "dispersion", case, "-flow_model", model, "-dispersion_k_num", "6",
                  "-output", out + ".h5", "-csv", out + ".csv"])
    return out + ".csv"


def main():
    mode, stripes, case, model = sys.argv[1:5]
    with tempfile.TemporaryDirectory() as tmp:
        if mode == "regenerate":
            with open(sweep([], stripes, case, model, tmp, "run")) as f, open(sys.argv[5], "w") as out:
                out.write(f.read())
            print("wrote", sys.argv[5])
        elif mode == "reference":
            got, ref = read(sweep([], stripes, case, model, tmp, "run")), read(sys.argv[5])
            assert len(got) == len(ref), "number of k-points differs"
            worst = 0.0
            for g, r in zip(got, ref):
                # Every row is compared: the verdict word, the converged flag, the reported growth
                # rate (NaN exactly where the verdict rests on no converged number) and the leading
                # candidate (converged rows to 1e-7; unconverged candidates, which depend on the
                # resolution by definition, to 1e-4, so a change of which eigenvalue is reported
                # still fails).
                assert g["verdict"] == r["verdict"], f"verdict differs at k = {r['k']}: {g['verdict']} vs {r['verdict']}"
                assert g["converged"] == r["converged"], f"converged flag differs at k = {r['k']}"
                assert g["degree"] == r["degree"], f"degree of the verdict differs at k = {r['k']}"
                if "sign" in r:  # the certified sign (+1, -1, 0): the verdict's evidence
                    assert float(g["sign"]) == float(r["sign"]), f"certified sign differs at k = {r['k']}"
                tol = 1e-7 if r["converged"] == "1" else 1e-4
                for key in ("growth_rate", "frequency", "candidate_re", "candidate_im"):
                    a, b = float(g[key]), float(r[key])
                    if b != b or a != a:  # NaN: no answer (ill-posed, unresolved, stable by the margin rule)
                        assert a != a and b != b, f"{key} at k = {r['k']}: {a}, reference {b}"
                        continue
                    err = abs(a - b) / max(abs(b), 1e-3)
                    if r["converged"] == "1":
                        worst = max(worst, err)
                    assert err < tol, f"{key} at k = {r['k']}: {a} vs reference {b}"
            print(f"max relative deviation from the reference: {worst:.2e}")
            print("1 passed, 0 failed")
        else:
            serial = open(sweep([], stripes, case, model, tmp, "serial")).read()
            parallel = open(sweep(["mpirun", "-n", "2"], stripes, case, model, tmp, "mpi")).read()
            assert serial == parallel, "mpirun -n 2 gives different numbers:\n" + serial + "\n" + parallel
            print("mpirun -n 2 reproduces the serial sweep digit for digit")
            print("1 passed, 0 failed")


if __name__ == "__main__":
    main()
