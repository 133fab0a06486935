#!/usr/bin/env python3
"""Render benchmark (docs/rendering.md "Time per frame"): the median time per
1280 x 720 frame of bench/render_10k.toml (10,000 particles, 60 x 90 gas
cells with the iso-line and arrows, a cylinder), per back end.

    python3 bench/render_bench.py --ibdem build/ibdem --repeats 5

Runs the scene once (three frames), then `ibdem render DIR --all` --repeats
times per back end (osmesa; egl when ibdem-render-egl is beside ibdem) and
prints the medians of the time per frame that `ibdem render` reports (read
the files, draw, read back, write the PNG): the first frame of a process
(it compiles the shaders) apart from the later ones, and the process's wall
time.
"""
import argparse
import os
import re
import statistics
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
FRAME = re.compile(r"ibdem: frame (\d+) .*\(([0-9.eE+-]+) s\)")


def render(binary, run_dir, backend, width, height):
    t0 = time.perf_counter()
    out = subprocess.run([binary, "render", run_dir, "--all", "--width", str(width), "--height", str(height),
                          "--backend", backend], capture_output=True, text=True, check=True).stdout
    wall = time.perf_counter() - t0
    times = [float(m.group(2)) for m in FRAME.finditer(out)]
    return times, wall


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ibdem", default="build/ibdem")
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--width", type=int, default=1280)
    ap.add_argument("--height", type=int, default=720)
    a = ap.parse_args()
    binary = os.path.abspath(a.ibdem)
    backends = ["osmesa"]
    if os.access(os.path.join(os.path.dirname(binary), "ibdem-render-egl"), os.X_OK):
        backends.append("egl")
    with tempfile.TemporaryDirectory(prefix="ibdem_render_bench_") as tmp:
        run_dir = os.path.join(tmp, "run")
        subprocess.run([binary, "run", os.path.join(HERE, "render_10k.toml"), "--out", run_dir, "--threads", "1",
                        "--quiet"], capture_output=True, text=True, check=True)
        print(f"render_10k: 10,000 particles, 60 x 90 gas, {a.width} x {a.height}, {a.repeats} repeats, "
              f"{os.cpu_count()} cores")
        print(f"{'backend':8} {'first frame':>12} {'later frames':>13} {'process':>9}  (medians, s)")
        for b in backends:
            first, later, walls = [], [], []
            for _ in range(a.repeats):
                times, wall = render(binary, run_dir, b, a.width, a.height)
                first.append(times[0])
                later += times[1:]
                walls.append(wall)
            print(f"{b:8} {statistics.median(first):12.3f} {statistics.median(later):13.3f} "
                  f"{statistics.median(walls):9.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
