#!/usr/bin/env python3
"""tools/tilt_analysis.py on tilt series whose stroboscopic answers are
known exactly (docs/results.md, case 3, reads its numbers).

    python3 tilt_analysis_test.py SOURCE_DIR

Each case is a run folder holding scene.resolved.toml (a box moving
y = A sin(2 pi f t), f = 55 Hz, A = 0.9 mm: Gamma = 10.96) and
analysis/probes/layers.csv with frames every 5 ms over 0-2 s, as
segregation_analysis.py --frames writes them, the tilt given:
- a slosh at f/4, 10 deg sin(2 pi (f/4) t + pi/4): once per cycle at
  phase 0 the argument steps by pi/2 from pi/4, so the signs go + + - -:
  every complete run is 2 cycles (36.4 ms), 100 % tilted (|tilt| 7.07
  deg, interpolation between 5 ms frames takes < 2.4 % off it: level 2
  is far below); the spectrum's peak at 13.75 Hz within its bin width
  (1 / 1.8 s); no variance above f/2;
- a tilt at the vibration frequency, 10 deg sin(2 pi f t): the frames
  alternate in sign, but read at phase 0.25 it is +10 deg every cycle and
  at 0.75 -10 deg (interpolated between frames at most 2.5 ms away: at
  least 10 cos(2 pi f 2.5 ms) = 6.5 deg in magnitude, above level 2): no
  reversal at either, and all of the variance above f/2;
- a constant tilt of 5 deg: no reversal, the sign persists beyond the
  window; a level bed (1 deg) counts as level in every cycle.
"""
import csv
import math
import os
import re
import subprocess
import sys
import tempfile

source = sys.argv[1]
tool = os.path.join(source, "tools", "tilt_analysis.py")
F, A = 55.0, 0.9e-3
failures = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        failures.append(what)


def make_run(root, name, tilt_deg):
    run = os.path.join(root, name)
    os.makedirs(os.path.join(run, "analysis", "probes"))
    with open(os.path.join(run, "scene.resolved.toml"), "w") as f:
        f.write('[scene]\nname = "tilt"\n\n[[bodies]]\nname = "box"\n\n'
                f'[bodies.motion]\ntype = "sinusoidal"\ndirection = [0.0, 1.0]\namplitude = {A}\nfrequency = {F}\n')
    with open(os.path.join(run, "analysis", "probes", "layers.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["t", "top_bronze", "bottom_bronze", "surface_slope", "floor_gap"])
        for k in range(401):
            t = 0.005 * k
            w.writerow([f"{t:.9g}", 0.25, 0.25, f"{math.tan(math.radians(tilt_deg(t))):.12g}", 0.0])
    return run


def run_tool(run, *args):
    r = subprocess.run([sys.executable, tool, run, *args], capture_output=True, text=True)
    print(r.stdout + r.stderr)
    if r.returncode != 0:
        failures.append(f"{run}: exit {r.returncode}")
    return r.stdout


def phase_line(out, phase):
    m = re.search(rf"phase {phase:.3f}: (.*)", out)
    return m.group(1) if m else ""


with tempfile.TemporaryDirectory() as root:
    # The f/4 slosh.
    run = make_run(root, "slosh", lambda t: 10 * math.sin(2 * math.pi * F / 4 * t + math.pi / 4))
    out = run_tool(run, "--phases", "0")
    m = re.search(r"dominant ([\d.]+) Hz .*?; ([\d.]+) % of the variance above f/2", out)
    check(m and abs(float(m.group(1)) - F / 4) <= 1 / 1.8, "f/4 slosh: dominant frequency 13.75 Hz within 1/T")
    check(m and float(m.group(2)) < 1.0, "f/4 slosh: no variance above f/2")
    check("Gamma = 10.96" in out, "Gamma = A (2 pi f)^2 / g = 10.96")
    line = phase_line(out, 0)
    check("tilted + 50 % / - 50 % / level 0 %" in line, "f/4 slosh at phase 0: half the cycles + and half -, none level")
    m = re.search(r"sign persists ([\d.]+) cycles median .*quartiles ([\d.]+)-([\d.]+), longest (\d+)", line)
    check(m and m.groups() == ("2", "2", "2", "2"), "f/4 slosh: every complete run is 2 cycles")
    with open(os.path.join(run, "analysis", "probes", "tilt_stroboscopic.csv")) as f:
        rows = list(csv.DictReader(f))
    first = float(rows[0]["t"])
    check(abs(first * F - round(first * F)) < 1e-9 and first >= 0.2,
          "the written series: its first sample at phase 0 of a cycle, from 0.2 s on")
    check(all(abs(abs(float(r["tilt_deg_phase_0"])) - 10 * math.sqrt(0.5)) < 0.024 * 10 for r in rows),
          "the written series: |tilt| 7.07 deg within the interpolation's 2.4 %")

    # A tilt at the vibration frequency: alternating in the frames, fixed once per cycle.
    run = make_run(root, "at_f", lambda t: 10 * math.sin(2 * math.pi * F * t))
    out = run_tool(run)
    m = re.search(r"([\d.]+) % of the variance above f/2", out)
    check(m and float(m.group(1)) > 99.0, "tilt at f: all of its variance above f/2")
    check("tilted + 100 %" in phase_line(out, 0.25) and "0 reversals" in phase_line(out, 0.25),
          "tilt at f, phase 0.25: + in every cycle, no reversal")
    check("- 100 %" in phase_line(out, 0.75) and "0 reversals" in phase_line(out, 0.75),
          "tilt at f, phase 0.75: - in every cycle, no reversal")

    # Constant and level.
    out = run_tool(make_run(root, "constant", lambda t: 5.0))
    check("the sign persists beyond the window" in phase_line(out, 0) and "0 reversals" in phase_line(out, 0),
          "a constant tilt: no reversal, persists beyond the window")
    out = run_tool(make_run(root, "level", lambda t: 1.0))
    check("level 100 %" in phase_line(out, 0.5), "a 1 deg tilt is level at --level 2")

    # Bad input: a named message and exit != 0, no traceback.
    r = subprocess.run([sys.executable, tool, run, "--phases", "1.5"], capture_output=True, text=True)
    check(r.returncode != 0 and "--phases" in r.stderr and "Traceback" not in r.stderr, "a phase outside [0, 1) refused")
    r = subprocess.run([sys.executable, tool, os.path.join(root, "none")], capture_output=True, text=True)
    check(r.returncode != 0 and "Traceback" not in r.stderr, "a folder without a scene refused without a traceback")

print(f"{len(failures)} failure(s)")
sys.exit(1 if failures else 0)
