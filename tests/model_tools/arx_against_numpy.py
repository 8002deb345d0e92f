#!/usr/bin/env python3
"""ARX estimates of `hil-model identify` against an independent least squares (numpy.linalg.lstsq
on the regression written out here), on data written here: a CSV with a time column, an ARX(2,2,1)
with noise, and a second run with mean removal. Usage: arx_against_numpy.py HIL_MODEL WORKDIR"""
import csv
import json
import os
import subprocess
import sys

import numpy as np


def write_data(path, n, seed, offset):
    rng = np.random.default_rng(seed)
    u = np.where(rng.random(n) < 0.5, -1.0, 1.0) + offset
    e = 0.05 * rng.standard_normal(n)
    y = np.zeros(n)
    for t in range(n):
        y[t] = (1.5 * (y[t - 1] if t >= 1 else 0) - 0.7 * (y[t - 2] if t >= 2 else 0)
                + 1.0 * (u[t - 1] if t >= 1 else 0) + 0.5 * (u[t - 2] if t >= 2 else 0) + e[t])
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "duty", "x_m"])
        for t in range(n):
            w.writerow([f"{0.01 * t:.6f}", repr(u[t]), repr(y[t])])
    return u, y


def numpy_arx(u, y, na, nb, nk):
    n0 = max(na, nk + nb - 1)
    rows = []
    for t in range(n0, len(y)):
        rows.append([-y[t - i] for i in range(1, na + 1)] + [u[t - nk - j] for j in range(nb)])
    theta, *_ = np.linalg.lstsq(np.array(rows), y[n0:], rcond=None)
    return [1.0] + list(theta[:na]), [0.0] * nk + list(theta[na:])


def identify(exe, path, extra):
    cmd = [exe, "identify", "--data", path, "--input", "duty", "--output", "x_m", "--time",
           "time_s", "--na", "2", "--nb", "2", "--nk", "1", "--estimation", "1000",
           "--validation", "500", "--json"] + extra
    out = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    return json.loads(out)["models"][0]


def compare(name, got, want):
    worst = max(abs(g - w) / max(1.0, abs(w)) for g, w in zip(got, want))
    print(f"{name}: hil-model {np.round(got, 6).tolist()} numpy {np.round(want, 6).tolist()}"
          f" worst relative difference {worst:.2e}")
    if len(got) != len(want) or worst > 1e-9:
        sys.exit(f"FAIL: {name} differs from numpy's least squares")


def main():
    exe, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    path = os.path.join(work, "arx221.csv")
    u, y = write_data(path, 1500, 2026, 0.3)
    m = identify(exe, path, [])
    A, B = numpy_arx(u[:1000], y[:1000], 2, 2, 1)
    compare("A", m["A"], A)
    compare("B", m["B"], B)
    m = identify(exe, path, ["--remove-mean"])
    A, B = numpy_arx(u[:1000] - u[:1000].mean(), y[:1000] - y[:1000].mean(), 2, 2, 1)
    compare("A (mean removed)", m["A"], A)
    compare("B (mean removed)", m["B"], B)
    if abs(m["A"][1] + 1.5) > 0.05 or abs(m["B"][1] - 1.0) > 0.05:
        sys.exit("FAIL: the estimate is far from the true a1 = -1.5, b1 = 1.0")
    print("PASS")


if __name__ == "__main__":
    main()
