#!/usr/bin/env python3
"""The vibrated bed's surface tilt read stroboscopically (the paper's
Fig. 8 in vacuum: "the surface of bed becomes severely tilted after the
early stage of vibration"; docs/results.md, case 3).

    python3 tools/tilt_analysis.py RUN_DIR [RUN_DIR ...] [--from 0.2]
        [--phases 0,0.25,0.5,0.75] [--level 2] [--frequency F]

Reads RUN_DIR/analysis/probes/layers.csv (the per-frame surface_slope,
dy/dx of the 97th-percentile height across the box, that
tools/segregation_analysis.py --frames writes) and the box's vibration
frequency from RUN_DIR/scene.resolved.toml (the sinusoidal body motion;
or --frequency). Phase 0 is t = 0 of y = A sin(2 pi f t), the box at
mid-stroke moving up. For each run, from --from seconds on:

- the tilt angle's spectrum over the frames: its dominant frequency (the
  periodogram's largest peak, smoothed over 5 bins) as a multiple of f,
  and the share of its variance above f/2, which a once-per-cycle
  (stroboscopic) reading cannot resolve (it aliases);
- the mean |tilt| by phase of the cycle (8 bins of the raw frames);
- per phase in --phases, the tilt once per cycle at that phase (linearly
  interpolated between the frames either side: the frames are not
  phase-locked, e.g. 5 ms frames at 55 Hz return to one phase every 11
  cycles), and the persistence of its sign: a sample beyond +-level
  degrees has a sign, one within is level and keeps the current sign; a
  run of one sign ends at the first sample of the other. Printed: the
  share of cycles tilted +, - and level, the reversals, and the lengths
  of the complete runs (those that begin and end with a reversal; the
  first and last are cut by the window) in cycles and ms: median,
  quartiles and longest.

The once-per-cycle series is written to
RUN_DIR/analysis/probes/tilt_stroboscopic.csv (t of the first phase, then
one column of degrees per phase). Plain Python 3, no numpy.
"""
import argparse
import cmath
import csv
import math
import os
import statistics
import tomllib


def motion_of(run):
    """The sinusoidal body motion's frequency (Hz) and amplitude (m) in RUN/scene.resolved.toml."""
    path = os.path.join(run, "scene.resolved.toml")
    try:
        with open(path, "rb") as f:
            scene = tomllib.load(f)
    except (OSError, tomllib.TOMLDecodeError) as e:
        raise SystemExit(f"tilt_analysis: {path}: {e}; give --frequency")
    for body in scene.get("bodies", []):
        m = body.get("motion")
        if isinstance(m, dict) and m.get("type") == "sinusoidal":
            return float(m["frequency"]), float(m["amplitude"])
    raise SystemExit(f"tilt_analysis: {path}: no body with a sinusoidal motion; give --frequency")


def read_tilt(run):
    """Frame times (s) and surface tilt angles (degrees)."""
    path = os.path.join(run, "analysis", "probes", "layers.csv")
    if not os.path.exists(path):
        raise SystemExit(f"tilt_analysis: {path} missing: run tools/segregation_analysis.py {run} --frames first")
    t, a = [], []
    with open(path) as f:
        for r in csv.DictReader(f):
            s = float(r["surface_slope"])
            if math.isfinite(s):
                t.append(float(r["t"]))
                a.append(math.degrees(math.atan(s)))
    return t, a


def spectrum(t, a, f):
    """Dominant frequency (Hz) of a (mean removed) and its variance share above f/2."""
    n = len(a)
    m = sum(a) / n
    x = [v - m for v in a]
    span = (t[-1] - t[0]) * n / (n - 1)
    dt = span / n
    power = []
    for k in range(1, n // 2 + 1):
        fk = k / span
        c = sum(v * cmath.exp(-2j * math.pi * fk * (tt - t[0])) for v, tt in zip(x, t))
        power.append((fk, abs(c) ** 2))
    total = sum(p for _, p in power)
    smooth = [sum(p for _, p in power[max(0, i - 2):i + 3]) for i in range(len(power))]
    peak = power[max(range(len(power)), key=lambda i: smooth[i])][0]
    above = sum(p for fk, p in power if fk > 0.5 * f) / total if total > 0 else 0.0
    return peak, above, 0.5 / dt


def interpolate(t, a, when):
    """a at time `when`, linearly between the frames either side (None outside)."""
    lo, hi = 0, len(t) - 1
    if when < t[0] or when > t[-1]:
        return None
    while hi - lo > 1:
        mid = (lo + hi) // 2
        if t[mid] <= when:
            lo = mid
        else:
            hi = mid
    if t[hi] == t[lo]:
        return a[lo]
    w = (when - t[lo]) / (t[hi] - t[lo])
    return (1 - w) * a[lo] + w * a[hi]


def strobe(t, a, f, phase, start):
    """(cycle, time, tilt) once per cycle at `phase`, from `start` on."""
    out = []
    n = math.ceil(start * f - phase - 1e-9)
    while True:
        when = (n + phase) / f
        v = interpolate(t, a, when)
        if v is None:
            if when > t[-1]:
                break
        else:
            out.append((n, when, v))
        n += 1
    return out


def sign_runs(values, level):
    """Lengths (in samples) of the runs of one sign, and whether each is complete."""
    runs = []  # [sign, first index, last index]
    for i, v in enumerate(values):
        s = 1 if v > level else -1 if v < -level else 0
        if s == 0:
            if runs:
                runs[-1][2] = i
            continue
        if runs and runs[-1][0] == s:
            runs[-1][2] = i
        else:
            runs.append([s, i, i])
    out = []
    for k, (s, first, last) in enumerate(runs):
        end = runs[k + 1][1] if k + 1 < len(runs) else last + 1
        out.append((s, end - first, 0 < k < len(runs) - 1))
    return out


def quartiles(xs):
    xs = sorted(xs)
    if len(xs) < 2:
        return xs[0], xs[0], xs[0]
    q = statistics.quantiles(xs, n=4, method="inclusive")
    return q[0], q[1], q[2]


def analyse(run, f, amplitude, start, phases, level):
    t_all, a_all = read_tilt(run)
    t = [x for x in t_all if x >= start]
    a = [v for x, v in zip(t_all, a_all) if x >= start]
    if len(t) < 8:
        raise SystemExit(f"tilt_analysis: {run}: fewer than 8 frames after t = {start} s")
    head = f"{run}: f = {f:g} Hz"
    if amplitude:
        # Dimensionless peak acceleration Gamma = A (2 pi f)^2 / g.
        head += f", A = {1e3 * amplitude:g} mm, Gamma = {amplitude * (2 * math.pi * f) ** 2 / 9.81:.2f}"
    print(f"{head}; {len(t)} frames {t[0]:.4g}-{t[-1]:.4g} s")
    peak, above, nyquist = spectrum(t, a, f)
    print(f"  tilt: mean {statistics.fmean(a):+.2f} deg, mean |tilt| {statistics.fmean(abs(v) for v in a):.2f} deg,"
          f" rms {math.sqrt(statistics.fmean(v * v for v in a)):.2f} deg")
    print(f"  spectrum (frames' Nyquist {nyquist:.0f} Hz): dominant {peak:.2f} Hz = f / {f / peak:.2f};"
          f" {100 * above:.1f} % of the variance above f/2 (aliased once per cycle)")
    bins = [[] for _ in range(8)]
    for x, v in zip(t, a):
        bins[int((f * x) % 1.0 * 8) % 8].append(abs(v))
    print("  mean |tilt| by phase (8 bins from 0):",
          " ".join(f"{statistics.fmean(b):.1f}" if b else "-" for b in bins), "deg")
    series = {}
    for phase in phases:
        s = strobe(t, a, f, phase, start)
        series[phase] = s
        vals = [v for _, _, v in s]
        runs = sign_runs(vals, level)
        plus = sum(v > level for v in vals) / len(vals)
        minus = sum(v < -level for v in vals) / len(vals)
        done = [n for _, n, c in runs if c]
        line = (f"  phase {phase:.3f}: {len(vals)} cycles, tilted + {100 * plus:.0f} % / - {100 * minus:.0f} %"
                f" / level {100 * (1 - plus - minus):.0f} %, mean |tilt| {statistics.fmean(abs(v) for v in vals):.1f} deg;"
                f" {max(0, len(runs) - 1)} reversals")
        if done:
            q1, med, q3 = quartiles(done)
            line += (f"; sign persists {med:g} cycles median ({1e3 * med / f:.0f} ms), quartiles {q1:g}-{q3:g},"
                     f" longest {max(done)} ({1e3 * max(done) / f:.0f} ms), {len(done)} complete runs")
        else:
            line += f"; no complete run: the sign persists beyond the window ({len(vals)} cycles)"
        print(line)
    out = os.path.join(run, "analysis", "probes", "tilt_stroboscopic.csv")
    with open(out, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["t"] + [f"tilt_deg_phase_{p:g}" for p in phases])
        cycles = sorted(set.intersection(*[set(n for n, _, _ in series[p]) for p in phases]))
        by = {p: {n: (when, v) for n, when, v in series[p]} for p in phases}
        for n in cycles:
            w.writerow([f"{by[phases[0]][n][0]:.9g}"] + [f"{by[p][n][1]:.6g}" for p in phases])
    print(f"  wrote {out}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--from", dest="start", type=float, default=0.2,
                    help="start of the window, s (default 0.2: after the early stage)")
    ap.add_argument("--phases", default="0,0.25,0.5,0.75", help="phases of the cycle to read, 0-1")
    ap.add_argument("--level", type=float, default=2.0,
                    help="|tilt| below this many degrees counts as level (default 2: the air bed's scatter)")
    ap.add_argument("--frequency", type=float, help="vibration frequency, Hz (default: from the scene)")
    o = ap.parse_args()
    phases = [float(p) for p in o.phases.split(",")]
    if any(not 0 <= p < 1 for p in phases):
        raise SystemExit(f"tilt_analysis: --phases {o.phases}: each phase must be in [0, 1)")
    for run in o.runs:
        f, amplitude = (o.frequency, None) if o.frequency else motion_of(run)
        analyse(run, f, amplitude, o.start, phases, o.level)


if __name__ == "__main__":
    main()
