#!/usr/bin/env python3
"""The paper's annulus measures across runs of one case with different
seeds (issue 21 item 4, docs/results.md): each run's figures as
tools/annulus_analysis.py takes them, then their mean +- standard
deviation across the runs, and the air-film intervals of all runs pooled
(median and quartiles).

    python3 tools/seeds_analysis.py RUN_DIR [RUN_DIR ...] [--from 0.05] [--upto T] [--frequency F]

Reads RUN_DIR/probes/annulus.csv (top, bottom; or, for the oscillating
tube, annulus_top_bottom.csv) and residence.csv (I at the last sample at
or before --upto). With --frequency F (the oscillating tube: 30) also the
left and right halves of annulus.csv: the phase of right against left at
F (antiphase: +-180 degrees). Plain Python 3, no numpy.
"""
import argparse
import os
import statistics
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from annulus_analysis import fourier, peaks, read  # noqa: E402


def run_figures(d, t0, t1, frequency=0.0):
    a = read(os.path.join(d, "probes", "annulus.csv"))
    phase = float("nan")
    if frequency > 0 and "left" in a:
        keep = [i for i, t in enumerate(a["t"]) if t0 <= t <= t1]
        t = [a["t"][i] for i in keep]
        left = fourier(t, [a["left"][i] for i in keep], frequency)[1]
        right = fourier(t, [a["right"][i] for i in keep], frequency)[1]
        phase = (right - left + 180.0) % 360.0 - 180.0
    if "top" not in a:  # the oscillating tube: left / right there, top / bottom beside
        a = read(os.path.join(d, "probes", "annulus_top_bottom.csv"))
    keep = [i for i, t in enumerate(a["t"]) if t0 <= t <= t1]
    t = [a["t"][i] for i in keep]
    top = [a["top"][i] for i in keep]
    bottom = [a["bottom"][i] for i in keep]
    pk = peaks(t, bottom)
    gaps = [b - a for a, b in zip(pk, pk[1:])]
    r = read(os.path.join(d, "probes", "residence.csv"))
    last = max(i for i, s in enumerate(r["t"]) if s <= t1 + 1e-9)
    return {
        "I": r["I"][last],
        "t_I": r["t"][last],
        "top": statistics.mean(top),
        "bottom": statistics.mean(bottom),
        "top_min": min(top),
        "bottom_more": 100.0 * sum(1 for u, v in zip(top, bottom) if v > u) / len(t),
        "film_median": 1e3 * statistics.median(gaps) if gaps else float("nan"),
        "films": len(pk),
        "gaps": gaps,
        "phase": phase,
    }


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("runs", nargs="+")
    p.add_argument("--from", dest="t0", type=float, default=0.05)
    p.add_argument("--upto", type=float, default=1e9)
    p.add_argument("--frequency", type=float, default=0.0)
    a = p.parse_args()
    figs = []
    for d in a.runs:
        f = run_figures(d, a.t0, a.upto, a.frequency)
        figs.append(f)
        print("%s: I %.4f at %.3f s; top %.4f (lowest %.4f), bottom %.4f; bottom more void %.1f %%; "
              "%d films, interval median %.1f ms" % (d, f["I"], f["t_I"], f["top"], f["top_min"], f["bottom"],
                                                      f["bottom_more"], f["films"], f["film_median"])
              + ("; right - left at %g Hz %.1f deg" % (a.frequency, f["phase"]) if a.frequency > 0 else ""))
    if len(figs) > 1:
        print("across %d runs (mean +- standard deviation):" % len(figs))
        for k, name in (("I", "residence index I"), ("top", "top half mean"), ("bottom", "bottom half mean"),
                        ("top_min", "top half lowest"), ("bottom_more", "bottom more void, %"),
                        ("film_median", "film interval median, ms"), ("phase", "right - left phase, deg")):
            if k == "phase" and a.frequency <= 0:
                continue
            v = [f[k] for f in figs]
            print("  %-26s %.4g +- %.2g" % (name, statistics.mean(v), statistics.stdev(v)))
    gaps = [g for f in figs for g in f["gaps"]]
    if len(gaps) > 1:
        q = statistics.quantiles(gaps, n=4)
        print("film intervals pooled: %d, median %.1f ms, quartiles %.1f-%.1f ms" % (
            len(gaps), 1e3 * statistics.median(gaps), 1e3 * q[0], 1e3 * q[2]))


if __name__ == "__main__":
    main()
