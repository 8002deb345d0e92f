#!/usr/bin/python3
"""Seed 001's identified models against the emulator's true discrete linearisation.

Reads the `hil-model identify --json` outputs given and the true model's `hil-model c2d --json`,
prints (and writes to OUT/NAME.md, OUT/NAME.json) a table: %FIT on the validation data, the poles next to
the true poles (the error: for each true pole, its nearest identified one, relative), the largest relative error of the frequency response over 0.1-10 Hz and of the
step response over the first second; writes OUT/NAME-bode.dat and, with gnuplot,
OUT/NAME-bode.svg titled TITLE.

Usage: seed001_compare.py OUT NAME TITLE TRUE.json MODEL.json [MODEL.json ...]"""
import json
import os
import shutil
import subprocess
import sys

import numpy as np


def poly_tf(num, den, ts):
    return {"num": np.array(num, float), "den": np.array(den, float), "ts": ts}


def freq(tf, f_hz):
    z = np.exp(1j * 2 * np.pi * f_hz * tf["ts"])
    return np.polyval(tf["num"], z) / np.polyval(tf["den"], z)


def step(tf, n):
    # Descending-power num/den in z -> difference equation in q^-1 with the relative degree.
    num, den = tf["num"], tf["den"]
    num = np.concatenate([np.zeros(len(den) - len(num)), num])
    y = np.zeros(n)
    for k in range(n):
        acc = sum(num[i] for i in range(len(num)) if k - i >= 0)  # u = 1 from k = 0
        acc -= sum(den[i] * y[k - i] for i in range(1, len(den)) if k - i >= 0)
        y[k] = acc / den[0]
    return y


def nearest(p, true_poles):
    return min(true_poles, key=lambda q: abs(q - p))


def fmt_poles(poles):
    out = []
    for p in sorted(poles, key=lambda c: -abs(c)):
        out.append(f"{p.real:.4f}" if abs(p.imag) < 1e-9 else f"{p.real:.4f}{p.imag:+.4f}i")
    return ", ".join(out)


def main():
    out_dir, name, title, true_path = sys.argv[1:5]
    model_paths = sys.argv[5:]
    t = json.load(open(true_path))["tf"]
    true = poly_tf(t["num"], t["den"], t["sample_time_s"])
    true_poles = np.roots(true["den"])
    f_hz = np.logspace(-1, 1, 200)
    g_true = freq(true, f_hz)
    y_true = step(true, 100)
    rows, bode = [], [f_hz, np.abs(g_true)]
    names = ["true"]
    for path in model_paths:
        j = json.load(open(path))
        for m in j["models"]:
            tf = m["discrete_tf"]
            model = poly_tf(tf["num"], tf["den"], tf["sample_time_s"])
            poles = np.roots(model["den"]) if len(model["den"]) > 1 else np.array([])
            g = freq(model, f_hz)
            y = step(model, 100)
            # How well the model places the true poles: for each, its nearest identified pole.
            pole_error = max(abs(q - nearest(q, poles)) / abs(q)
                             for q in true_poles) if len(poles) else float("nan")
            rows.append({
                "model": m["structure"],
                "fit1": m["validation"]["fit_one_step_percent"],
                "fits": m["validation"]["fit_simulation_percent"],
                "naic": m["naic"],
                "poles": fmt_poles(poles),
                "unstable_pole": max((p.real for p in poles if abs(p.imag) < 1e-9), default=0.0),
                "pole_error": pole_error,
                "freq_error": float(np.max(np.abs(g - g_true) / np.abs(g_true))),
                "step_error": float(np.max(np.abs(y - y_true)) / np.max(np.abs(y_true))),
            })
            bode.append(np.abs(g))
            names.append(m["structure"])
    lines = [f"true discrete linearisation (ZOH at {true['ts']} s): poles {fmt_poles(true_poles)}",
             "",
             "| model | FIT one-step (val) | FIT simulation (val) | nAIC | poles | true-pole error"
             " | frequency response error 0.1-10 Hz | step response error, 1 s |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        fits = f"{r['fits']:.2f} %" if r["fits"] > -999 else "< −999 % (diverges)"
        lines.append(f"| {r['model']} | {r['fit1']:.2f} % | {fits} | {r['naic']:.3f} | "
                     f"{r['poles']} | {100 * r['pole_error']:.2f} % | "
                     f"{100 * r['freq_error']:.1f} % | {100 * r['step_error']:.1f} % |")
    text = "\n".join(lines) + "\n"
    print(text, end="")
    with open(os.path.join(out_dir, f"{name}.md"), "w") as f:
        f.write(text)
    with open(os.path.join(out_dir, f"{name}.json"), "w") as f:
        json.dump({"true_poles": [[p.real, p.imag] for p in true_poles], "models": rows}, f,
                  indent=2)
    with open(os.path.join(out_dir, f"{name}-bode.dat"), "w") as f:
        f.write("# f_hz " + " ".join(f"|G|_{n}" for n in names) + "\n")
        for row in np.array(bode).T:
            f.write(" ".join(f"{v:.6g}" for v in row) + "\n")
    if shutil.which("gnuplot"):
        plots = ", ".join(
            f"'{name}-bode.dat' using 1:{i + 2} with lines lw {3 if i == 0 else 1.5} "
            f"{'dt 2 ' if i else ''}title '{n}'" for i, n in enumerate(names))
        script = ("set terminal svg size 800,480 font 'DejaVu Sans,12' background '#ffffff'\n"
                  f"set output '{name}-bode.svg'\nset logscale xy\nset grid\n"
                  "set xlabel 'frequency, Hz'\nset ylabel '|G(e^{jωT})|'\n"
                  f"set title '{title}'\n"
                  f"plot {plots}\n")
        subprocess.run(["gnuplot"], input=script, text=True, cwd=out_dir, check=True)
    for r in rows:
        if not np.isfinite(r["pole_error"]):
            sys.exit(f"FAIL: {r['model']} has no poles")


if __name__ == "__main__":
    main()
