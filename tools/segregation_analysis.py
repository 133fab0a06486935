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

With --frames, also the paper's end state ("a layer of bronze particles at
the top ... exclusively glass particles at the bottom"), from the particle
frames: the bronze number fraction of the top and of the bottom quarter of
the bed (the quarters by particle count; a random mixture of 25 % bronze
gives 0.25 in both, a bronze layer on top 1.0 and 0.0), and the tilt of
the bed surface (the paper's Fig. 8 in vacuum: "severely tilted"): the
least-squares slope across the box of the 97th-percentile particle height
in 8 columns; and the gap between the bed and the box floor (Fig. 11's
gap as the bed flies; the 1st percentile of the particles' lowest points
above the floor, the box probe's y plus --floor-offset), per frame, as
means over --window seconds, and the gap by phase of the vibration. The
per-frame values are kept in RUN_DIR/analysis/probes/layers.csv (a probe
folder: `ibdem plot RUN_DIR/analysis --probe layers --columns top_bronze`
draws them) and merged with what is already there, so the series stays
whole when the frames of earlier pieces of a run are on another machine
(scripts/run-state.sh carries analysis/).
Plain Python 3, no numpy.
"""
import argparse
import csv
import math
import os

from vtu_frames import frame_times, read_vtu


def same_frame(t, s):
    """Two frame times this close are one frame: 1e-8 relative is above the
    rounding of 9-digit times written by older versions (5e-9 at 1-10 s, where
    a 1e-9 s test made a second pass count every frame twice) and far below
    any frame interval."""
    return abs(t - s) < 1e-8 * max(1.0, abs(t))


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


COLUMNS = ["top_bronze", "bottom_bronze", "surface_slope", "floor_gap"]


def frame_measures(path, bronze, quarter, floor, columns=8):
    """One frame: the bronze number fraction of the top and bottom `quarter`
    of the particles by height; the surface slope (dy/dx of the
    97th-percentile height in `columns` columns across the particles' x
    range); the gap between the bed and the box floor at height `floor`
    (1st percentile of the particles' lowest points, y - d/2, minus floor;
    NaN without a floor); and the number of bronze particles."""
    a = read_vtu(path, ["Points", "material", "diameter"])
    ys = sorted((p[1], m == bronze) for p, m in zip(a["Points"], a["material"]))
    k = max(1, round(quarter * len(ys)))
    top = sum(b for _, b in ys[-k:]) / k
    bottom = sum(b for _, b in ys[:k]) / k
    xs = [p[0] for p in a["Points"]]
    x0, x1 = min(xs), max(xs)
    cols = [[] for _ in range(columns)]
    for p in a["Points"]:
        cols[min(columns - 1, int((p[0] - x0) / (x1 - x0) * columns))].append(p[1])
    cx, cy = [], []
    for c, hs in enumerate(cols):
        if hs:
            hs.sort()
            cx.append(x0 + (c + 0.5) * (x1 - x0) / columns)
            cy.append(hs[int(0.97 * (len(hs) - 1))])
    slope = fit(cx, cy)[0] if len(cx) >= 3 else math.nan
    gap = math.nan
    if floor is not None:
        lows = sorted(p[1] - 0.5 * d for p, d in zip(a["Points"], a["diameter"]))
        gap = lows[int(0.01 * (len(lows) - 1))] - floor
    return {"top_bronze": top, "bottom_bronze": bottom, "surface_slope": slope, "floor_gap": gap}, \
        sum(b for _, b in ys)


def layers(run, bronze, quarter, window, frequency, floor_offset):
    """Merges the frames' measures into RUN/analysis/probes/layers.csv and prints
    their means per window, and the floor gap by phase of the vibration."""
    out = os.path.join(run, "analysis", "probes", "layers.csv")
    rows = {}
    if os.path.exists(out):
        with open(out) as f:
            for r in csv.DictReader(f):
                t = float(r["t"])
                if not any(same_frame(t, s) for s in rows):  # drops rows doubled by older versions
                    rows[t] = {c: float(r.get(c, "nan")) for c in COLUMNS}
    box_path = os.path.join(run, "probes", "box.csv")
    box = read(box_path) if os.path.exists(box_path) else None

    def floor_at(t):  # the box probe's y (the body origin) at the nearest sample, plus the offset
        if not box:
            return None
        i = min(range(len(box["t"])), key=lambda q: abs(box["t"][q] - t))
        return box["y"][i] + floor_offset

    added = 0
    n_bronze = None
    for t, path in frame_times(run):
        if not os.path.exists(path) or any(same_frame(t, s) for s in rows):
            continue
        rows[t], n_bronze = frame_measures(path, bronze, quarter, floor_at(t))
        added += 1
    if not rows:
        print(f"  layers: no frames and no {out}")
        return
    os.makedirs(os.path.dirname(out), exist_ok=True)
    with open(out + ".tmp", "w") as f:
        f.write("t," + ",".join(COLUMNS) + "\n")
        for t in sorted(rows):
            f.write(f"{t:.12g}," + ",".join(f"{rows[t][c]:.6g}" for c in COLUMNS) + "\n")
    os.replace(out + ".tmp", out)
    ts = sorted(rows)
    extra = f"; material {bronze} has {n_bronze} particles" if n_bronze is not None else ""
    print(f"  frames ({out}: {len(ts)} frames, {added} new{extra}); bronze fraction of the"
          f" top / bottom {100 * quarter:g} % of the particles by height; surface slope (mean, and mean |slope|"
          f" in degrees); gap below the bed; means over {window:g} s:")

    def mean(sel, c):
        v = [r[c] for r in sel if not math.isnan(r[c])]
        return sum(v) / len(v) if v else math.nan

    k = 0
    while k * window <= ts[-1] + 1e-12:
        sel = [rows[t] for t in ts if k * window <= t < (k + 1) * window]
        if sel:
            slope = mean(sel, "surface_slope")
            tilt = sum(abs(math.degrees(math.atan(r["surface_slope"]))) for r in sel) / len(sel)
            print(f"    {k * window:6.3f} - {(k + 1) * window:6.3f} s  top {mean(sel, 'top_bronze'):.3f}"
                  f"  bottom {mean(sel, 'bottom_bronze'):.3f}  slope {slope:+.3f}"
                  f" ({math.degrees(math.atan(slope)):+.1f} deg, |tilt| {tilt:.1f} deg)"
                  f"  gap {1e3 * mean(sel, 'floor_gap'):.3f} mm  ({len(sel)} frames)")
        k += 1
    # The gap against the phase of y = A sin(2 pi f t) (Fig. 11: it opens
    # as the box passes its top and closes as the bed lands), after 20 ms.
    bins = [[] for _ in range(8)]
    for t in ts:
        if t >= 0.02 and not math.isnan(rows[t]["floor_gap"]):
            bins[int((t * frequency) % 1.0 * 8)].append(rows[t]["floor_gap"])
    if any(bins):
        print("    gap below the bed by phase of the box motion (0: mid-stroke going up, 0.25: top, 0.75: bottom):")
        print("     " + "  ".join(f"{q / 8:.3f}-{(q + 1) / 8:.3f}: {1e3 * sum(b) / len(b):.3f} mm (n={len(b)})"
                                  for q, b in enumerate(bins) if b))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--frequency", type=float, default=55.0)
    ap.add_argument("--frames", action="store_true", help="also the top/bottom layer fractions from the frames")
    ap.add_argument("--bronze-material", type=int, default=0,
                    help="index of the bronze material in the frames' material array (0: the scenes' first)")
    ap.add_argument("--quarter", type=float, default=0.25, help="fraction of the particles in a layer")
    ap.add_argument("--window", type=float, default=0.1, help="averaging window for the layer fractions (s)")
    ap.add_argument("--floor-offset", type=float, default=0.0,
                    help="height of the box floor above the body origin (m; 0 for geometry/vibrated_box_*.stl)")
    a = ap.parse_args()
    for r in a.runs:
        analyse(r, a.frequency)
        if a.frames:
            layers(r, a.bronze_material, a.quarter, a.window, a.frequency, a.floor_offset)


if __name__ == "__main__":
    main()
