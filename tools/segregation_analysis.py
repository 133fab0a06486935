#!/usr/bin/env python3
"""The vibrated bed's segregation measures (the paper's Fig. 12) from runs'
probes (docs/results.md).

    python3 tools/segregation_analysis.py RUN_DIR [RUN_DIR ...] [--frequency 55]

Reads RUN_DIR/probes/relative_height.csv (t, dh = mean height of bronze
minus glass) and box.csv (the box's y and vy), and prints for each run:
- dh at t = 0 (the random mixture is not exactly zero) and the mean of dh
  over each full vibration cycle (1/f), first and last;
- the least-squares slope of the cycle means against time (mm/s) with its
  standard error, and the rise = last cycle mean - first cycle mean;
- how dh changes while the box moves up and while it moves down (the
  paper: it falls as the box rises, rises more as the box falls): the sum
  of the increments of dh over the samples with vy > 0 and with vy < 0.
Plain Python 3, no numpy.
"""
import argparse
import csv
import math
import os


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def fit(x, y):
    """Least-squares slope and its standard error."""
    n = len(x)
    if n < 3:
        return math.nan, math.nan
    mx, my = sum(x) / n, sum(y) / n
    sxx = sum((a - mx) ** 2 for a in x)
    b = sum((a - mx) * (c - my) for a, c in zip(x, y)) / sxx
    res = sum((c - my - b * (a - mx)) ** 2 for a, c in zip(x, y))
    return b, math.sqrt(res / (n - 2) / sxx)


def analyse(run, f):
    rh = read(os.path.join(run, "probes", "relative_height.csv"))
    t, dh = rh["t"], rh["dh"]
    period = 1.0 / f
    cycles = []  # (cycle centre, mean dh)
    k = 0
    while (k + 1) * period <= t[-1] + 1e-12:
        vals = [d for s, d in zip(t, dh) if k * period <= s < (k + 1) * period]
        if vals:
            cycles.append(((k + 0.5) * period, sum(vals) / len(vals)))
        k += 1
    print(f"{run}: t = {t[0]:.4f} .. {t[-1]:.4f} s, {len(t)} samples, {len(cycles)} full cycles at {f:g} Hz")
    print(f"  dh(0)                    {dh[0] * 1e3:+.4f} mm")
    if cycles:
        print(f"  first / last cycle mean  {cycles[0][1] * 1e3:+.4f} / {cycles[-1][1] * 1e3:+.4f} mm"
              f"  (rise {1e3 * (cycles[-1][1] - cycles[0][1]):+.4f} mm)")
        b, e = fit([c[0] for c in cycles], [c[1] for c in cycles])
        print(f"  slope of the cycle means {b * 1e3:+.4f} +- {e * 1e3:.4f} mm/s")
        lo, hi = min(c[1] for c in cycles), max(c[1] for c in cycles)
        print(f"  cycle means range        {lo * 1e3:+.4f} .. {hi * 1e3:+.4f} mm")
    box = os.path.join(run, "probes", "box.csv")
    if os.path.exists(box):
        b = read(box)
        vy = dict(zip(b["t"], b["vy"]))
        up = down = 0.0
        for i in range(1, len(t)):
            v = vy.get(t[i - 1])
            if v is None:
                continue
            if v > 0:
                up += dh[i] - dh[i - 1]
            elif v < 0:
                down += dh[i] - dh[i - 1]
        print(f"  dh change with the box moving up / down  {up * 1e3:+.4f} / {down * 1e3:+.4f} mm")
    return cycles


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--frequency", type=float, default=55.0)
    a = ap.parse_args()
    for r in a.runs:
        analyse(r, a.frequency)


if __name__ == "__main__":
    main()
