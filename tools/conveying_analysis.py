#!/usr/bin/env python3
"""The pneumatic conveying measures (the paper's Fig. 14) from runs
(docs/results.md).

    python3 tools/conveying_analysis.py RUN_DIR [RUN_DIR ...] [--axis 0]

For each run prints:
- from probes/velocity_histogram.csv (number fraction of particles against
  their time-averaged axial velocity): the fractions in the paper's bins
  below 0, 0-0.05, 0.05-0.1, 0.1-0.15 and above 0.15 m/s, and the mean;
- from the particle frames (frames/particles_*.vtu, every [output]
  interval): the mean axial particle velocity against time, to show when
  the conveying became steady, and its mean over the histogram's window;
  and the same histogram from the frames (each particle's velocity
  averaged over the frames from --from on, by id): coarser in time than
  the probe's 1 ms samples, but available while a run is still going.
Plain Python 3, no numpy (tools/vtu_frames.py reads the frames).
"""
import argparse
import csv
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from vtu_frames import frames  # noqa: E402

PAPER_BINS = [(-1e9, 0.0), (0.0, 0.05), (0.05, 0.10), (0.10, 0.15), (0.15, 1e9)]
LABELS = ["< 0", "0-0.05", "0.05-0.10", "0.10-0.15", "> 0.15"]


def histogram(run):
    path = os.path.join(run, "probes", "velocity_histogram.csv")
    if not os.path.exists(path):
        return []
    with open(path) as f:
        rows = [(float(r["bin_lower"]), float(r["bin_upper"]), float(r["fraction"])) for r in csv.DictReader(f)]
    return rows


def binned(rows):
    """Fractions in PAPER_BINS; the probe's bins are 0.05 m/s wide and
    aligned on multiples of their width, so each falls in one paper bin."""
    out = [0.0] * len(PAPER_BINS)
    for lo, hi, frac in rows:
        mid = 0.5 * (lo + hi)
        for k, (a, b) in enumerate(PAPER_BINS):
            if a <= mid < b:
                out[k] += frac
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--axis", type=int, default=0, help="conveying axis (0 = x)")
    ap.add_argument("--from", dest="t_from", type=float, default=0.2, help="start of the averaging window, s")
    a = ap.parse_args()
    for run in a.runs:
        print(f"{run}:")
        rows = histogram(run)
        if rows:
            b = binned(rows)
            print("  number fraction by time-averaged axial velocity (m/s): " +
                  ", ".join(f"{l} {100 * v:.1f} %" for l, v in zip(LABELS, b)))
            mean = sum(0.5 * (lo + hi) * f for lo, hi, f in rows)
            print(f"  mean of the histogram (bin centres) {mean:.4f} m/s")
        else:
            print("  no histogram yet (it is written when the run ends)")
        series = []
        sums, nwin = {}, 0
        for t, arr in frames(run, ["velocity", "id"]):
            v = arr["velocity"]
            series.append((t, sum(x[a.axis] for x in v) / len(v)))
            if t >= a.t_from - 1e-12:
                nwin += 1
                for i, x in zip(arr["id"], v):
                    sums[i] = sums.get(i, 0.0) + x[a.axis]
        if nwin:
            avg = [s / nwin for s in sums.values()]
            counts = [0] * len(PAPER_BINS)
            for u in avg:
                for k, (lo, hi) in enumerate(PAPER_BINS):
                    if lo <= u < hi:
                        counts[k] += 1
            print(f"  from {nwin} frames (t >= {a.t_from:g} s): " +
                  ", ".join(f"{l} {100 * c / len(avg):.1f} %" for l, c in zip(LABELS, counts)) +
                  f"; mean {sum(avg) / len(avg):.4f} m/s")
        if series:
            print("  mean axial particle velocity (m/s) against time:")
            step = max(1, len(series) // 20)
            for t, m in series[::step]:
                print(f"    t = {t:7.3f} s  {m:.4f}")
            win = [m for t, m in series if t >= a.t_from]
            if win:
                print(f"  mean over t >= {a.t_from:g} s ({len(win)} frames): {sum(win) / len(win):.4f} m/s")


if __name__ == "__main__":
    main()
