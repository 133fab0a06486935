#!/usr/bin/env python3
"""The pneumatic conveying measures (the paper's Fig. 14) from runs
(docs/results.md).

    python3 tools/conveying_analysis.py RUN_DIR [RUN_DIR ...] [--axis 0]

For each run prints:
- from probes/velocity_histogram.csv (number fraction of particles against
  their time-averaged axial velocity): the fractions in the paper's bins
  below 0, 0-0.05, 0.05-0.1, 0.1-0.15 and above 0.15 m/s, and the mean;
- from the particle frames (frames/particles_*.vtu, every [output]
  interval): the mean axial particle velocity and the fraction of
  particles at rest against time, and the same histogram for each window
  of --windows (T0-T1 on frame times): each particle's time-averaged
  velocity is its displacement over the window (periodic x unwrapped,
  by id) divided by its length, exact whatever the frame spacing, and
  available while a run is still going.
Plain Python 3, no numpy (tools/vtu_frames.py reads the frames).
"""
import argparse
import csv
import math
import os
import sys
import tomllib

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


def period(run, axis):
    """The domain's length along the conveying axis (the run is periodic there)."""
    with open(os.path.join(run, "scene.resolved.toml"), "rb") as f:
        d = tomllib.load(f)["domain"]
    return d["upper"][axis] - d["lower"][axis]


def fractions(values):
    counts = [0] * len(PAPER_BINS)
    for u in values:
        for k, (lo, hi) in enumerate(PAPER_BINS):
            if lo <= u < hi:
                counts[k] += 1
    return [c / len(values) for c in counts]


def window(text):
    a, b = text.split("-")
    return float(a), float(b)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--axis", type=int, default=0, help="conveying axis (0 = x)")
    ap.add_argument("--windows", default="0-0.05,0-0.1,0-0.2",
                    help="averaging windows T0-T1 (s), comma-separated, for the histograms from the frames")
    ap.add_argument("--rest", type=float, default=1e-3, help="speed (m/s) below which a particle counts as at rest")
    a = ap.parse_args()
    wins = [window(w) for w in a.windows.split(",")]
    for run in a.runs:
        print(f"{run}:")
        rows = histogram(run)
        if rows:
            b = binned(rows)
            print("  probe histogram (number fraction by time-averaged axial velocity, m/s): " +
                  ", ".join(f"{l} {100 * v:.1f} %" for l, v in zip(LABELS, b)))
            mean = sum(0.5 * (lo + hi) * f for lo, hi, f in rows)
            print(f"  mean of the histogram (bin centres) {mean:.4f} m/s")
        else:
            print("  no probe histogram yet (it is written when the run ends)")
        L = period(run, a.axis)
        series, unwrapped, last, times = [], {}, {}, []
        pos_at = []  # (t, {id: unwrapped axial position})
        for t, arr in frames(run, ["velocity", "id", "Points"]):
            v, ids, pts = arr["velocity"], arr["id"], arr["Points"]
            rest = sum(1 for x in v if math.sqrt(x[0] ** 2 + x[1] ** 2 + x[2] ** 2) < a.rest)
            series.append((t, sum(x[a.axis] for x in v) / len(v), rest / len(v)))
            for i, p in zip(ids, pts):
                x = p[a.axis]
                if i in last:  # unwrap: a particle moves far less than L/2 between frames
                    dx = x - last[i]
                    dx -= L * round(dx / L)
                    unwrapped[i] += dx
                else:
                    unwrapped[i] = x
                last[i] = x
            pos_at.append((t, dict(unwrapped)))
        # Each particle's time-averaged axial velocity over a window: its
        # displacement over the window's length (exact whatever the frame spacing).
        def at(t):  # the frame nearest to t, if within half a frame spacing
            if not pos_at:
                return None
            tf, p = min(pos_at, key=lambda e: abs(e[0] - t))
            gap = (pos_at[-1][0] - pos_at[0][0]) / max(1, len(pos_at) - 1)
            return (tf, p) if abs(tf - t) <= 0.5 * gap + 1e-12 else None
        for t0, t1 in wins:
            e0, e1 = at(t0), at(t1)
            if e0 is None or e1 is None or e1[0] <= e0[0]:
                print(f"  window {t0:g}-{t1:g} s: no frames at both ends yet")
                continue
            (t0, p0), (t1, p1) = e0, e1
            avg = [(p1[i] - p0[i]) / (t1 - t0) for i in p0 if i in p1]
            f = fractions(avg)
            print(f"  window {t0:.4g}-{t1:.4g} s (displacement / time, {len(avg)} particles): " +
                  ", ".join(f"{l} {100 * x:.1f} %" for l, x in zip(LABELS, f)) +
                  f"; mean {sum(avg) / len(avg):.4f} m/s")
        if series:
            print(f"  mean axial particle velocity (m/s) and fraction at rest (speed < {a.rest:g} m/s) against time:")
            step = max(1, len(series) // 25)
            for t, m, r in series[::step]:
                print(f"    t = {t:7.3f} s  {m:.4f}  {100 * r:5.1f} %")


if __name__ == "__main__":
    main()
