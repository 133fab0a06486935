#!/usr/bin/env python3
"""The paper's annulus measures from a run's probes (docs/results.md).

    python3 tools/annulus_analysis.py RUN_DIR [--from 0.05] [--frequency 30]

Reads RUN_DIR/probes/annulus*.csv (annulus_void_fraction: t, top, bottom or
left, right, body position) and residence.csv (t, I, t_mean), and prints:
- per annulus file, the mean of each half after --from, the fraction of the
  samples in which the bottom (right) half is the more void, and the
  dominant period of each half (the highest peak of the autocorrelation
  between 10 and 200 ms);
- with --frequency f: each half's Fourier amplitude and phase at f and the
  phase difference between the halves (antiphase = 180 degrees) and against
  the body's displacement;
- the residence index I and t_mean at the last sample (Eqs. 31-32).
Plain Python 3, no numpy.
"""
import argparse
import cmath
import csv
import glob
import math
import os
import statistics


def read(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def period(t, x, lo=0.010, hi=0.200):
    """Autocorrelation peaks in [lo, hi] s: (lag of the first peak above 0.1,
    lag of the highest peak, its value), None where there is none."""
    n = len(x)
    if n < 4:
        return None
    dt = (t[-1] - t[0]) / (n - 1)
    m = statistics.mean(x)
    y = [v - m for v in x]
    var = sum(v * v for v in y)
    if var == 0:
        return None
    best, lag_best, first = -2.0, None, None
    prev2 = prev = None
    for lag in range(1, min(n - 1, int(hi / dt) + 2)):
        c = sum(y[i] * y[i + lag] for i in range(n - lag)) / var
        if prev is not None and prev2 is not None and prev > prev2 and prev >= c and lo <= (lag - 1) * dt <= hi:
            if prev > best:
                best, lag_best = prev, (lag - 1) * dt
            if first is None and prev > 0.1:
                first = (lag - 1) * dt
        prev2, prev = prev, c
    return first, lag_best, best


def peaks(t, x, window=0.010, rise=0.04):
    """Times of the local maxima that are the largest within +-window s and
    stand at least `rise` above the lowest value since the previous peak
    (air films reaching the annulus)."""
    n = len(x)
    dt = (t[-1] - t[0]) / (n - 1)
    w = max(1, int(round(window / dt)))
    out, low = [], x[0]
    for i in range(n):
        low = min(low, x[i])
        seg = x[max(0, i - w):i + w + 1]
        if x[i] == max(seg) and x[i] - low >= rise and 0 < i < n - 1:
            out.append(t[i])
            low = x[i]
    return out


def fourier(t, x, f):
    m = statistics.mean(x)
    z = sum((v - m) * cmath.exp(-2j * math.pi * f * s) for s, v in zip(t, x)) * 2 / len(x)
    return abs(z), math.degrees(cmath.phase(z))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("run")
    ap.add_argument("--from", dest="t0", type=float, default=0.05)
    ap.add_argument("--frequency", type=float, default=0.0)
    a = ap.parse_args()
    for path in sorted(glob.glob(os.path.join(a.run, "probes", "annulus*.csv"))):
        d = read(path)
        if not d:
            continue
        halves = ("top", "bottom") if "top" in d else ("left", "right")
        keep = [i for i, s in enumerate(d["t"]) if s >= a.t0]
        t = [d["t"][i] for i in keep]
        print("%s: %d samples, t = %.4f .. %.4f s" % (os.path.basename(path), len(t), t[0], t[-1]))
        x = {h: [d[h][i] for i in keep] for h in halves}
        for h in halves:
            p = period(t, x[h])
            ms = lambda v: "%.1f ms" % (1e3 * v) if v else "-"
            print("  %-6s mean %.4f  min %.4f  max %.4f  autocorrelation: first peak > 0.1 at %s, highest %s (%.2f)" % (
                h, statistics.mean(x[h]), min(x[h]), max(x[h]), ms(p[0]), ms(p[1]), p[2]) if p else
                  "  %-6s mean %.4f" % (h, statistics.mean(x[h])))
        for h in halves:
            pk = peaks(t, x[h])
            gaps = [b - a for a, b in zip(pk, pk[1:])]
            if gaps:
                print("  %-6s %d peaks rising >= 0.04: interval median %.1f ms (quartiles %.1f-%.1f ms)" % (
                    h, len(pk), 1e3 * statistics.median(gaps),
                    1e3 * statistics.quantiles(gaps, n=4)[0] if len(gaps) > 1 else 1e3 * gaps[0],
                    1e3 * statistics.quantiles(gaps, n=4)[2] if len(gaps) > 1 else 1e3 * gaps[0]))
        second_more = sum(1 for u, v in zip(x[halves[0]], x[halves[1]]) if v > u) / len(t)
        print("  %s more void than %s in %.1f %% of the samples" % (halves[1], halves[0], 100 * second_more))
        if a.frequency > 0:
            ph = {}
            for h in halves:
                amp, ph[h] = fourier(t, x[h], a.frequency)
                print("  %-6s at %g Hz: amplitude %.4f, phase %.1f deg" % (h, a.frequency, amp, ph[h]))
            diff = (ph[halves[1]] - ph[halves[0]] + 180) % 360 - 180
            print("  phase %s - %s: %.1f deg (antiphase: +-180)" % (halves[1], halves[0], diff))
            if "body_x" in d:
                bx = [d["body_x"][i] for i in keep]
                amp, pb = fourier(t, bx, a.frequency)
                print("  body_x at %g Hz: amplitude %.3g m, phase %.1f deg" % (a.frequency, amp, pb))
                for h in halves:
                    print("  phase %s - body_x: %.1f deg" % (h, (ph[h] - pb + 180) % 360 - 180))
    res = os.path.join(a.run, "probes", "residence.csv")
    if os.path.exists(res):
        d = read(res)
        if d:
            print("residence index at t = %.4f s: I = %.4f, t_mean = %.4g s" % (d["t"][-1], d["I"][-1], d["t_mean"][-1]))


if __name__ == "__main__":
    main()
