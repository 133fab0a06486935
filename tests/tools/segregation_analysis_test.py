#!/usr/bin/env python3
"""tools/segregation_analysis.py --frames against arrangements whose
answers are known exactly (docs/results.md, case 3, reads its numbers).

    python3 segregation_analysis_test.py IBDEM_BINARY SOURCE_DIR

Builds 2-D beds of 256 particles (d = 100 um, on a square lattice of
pitch 120 um, so nothing touches) in the vibrated box of case 3 held fixed,
floor at y = 1.5 mm: three rows of 64 glass particles under one row of 64
bronze, the lowest row 0.5 mm above the floor; once flat, once tilted by
dy/dx = 0.05. ibdem writes the frame at t = 0 and the probes; the tool must
find:
- flat: top quarter all bronze (1.0), bottom quarter no bronze (0.0);
  tilted (the rows rise 0.38 mm across, three pitches): the fractions of
  the definition counted here from the positions written;
- the gap below the bed: 0.5 mm flat; tilted, the 1st percentile is the
  third-lowest particle (index 2 of 256), 0.5 mm + 2 pitches x 0.05;
- the surface slope: 0 for the flat bed (exact), and for the tilted one
  0.05 x 8/7.875 = 0.05079: the 97th-percentile particle of each of the 8
  columns is the second of its 8 in the row, 8 pitches on per column while
  the column centres move 7.875 pitches (the x range is 63 pitches); 1e-6;
- dh(0) from the relative_height probe (mean bronze minus mean glass
  height) = 3 s - s = 2 s = 0.24 mm for the flat bed.
"""
import csv
import os
import re
import subprocess
import sys
import tempfile

ibdem, source = sys.argv[1], sys.argv[2]
tool = os.path.join(source, "tools", "segregation_analysis.py")
box = os.path.join(source, "geometry", "vibrated_box_8.25x13.2mm.stl")
D, PITCH, FLOOR, GAP = 100e-6, 120e-6, 1.5e-3, 0.5e-3
X0 = 1.0e-3

SCENE = """[scene]
name = "layers"
dimensions = 2
end_time = 2e-7
seed = 1

[domain]
lower = [0.0, 0.0]
upper = [0.00975, 0.01625]
gravity = [0.0, -9.81]
wall_material = "wall"

[materials.bronze]
density = 8900.0
youngs_modulus = 110e9
poisson_ratio = 0.3

[materials.glass]
density = 2525.0
youngs_modulus = 63e9
poisson_ratio = 0.3

[materials.wall]
density = 2525.0
youngs_modulus = 63e9
poisson_ratio = 0.3

{contacts}
[[particles]]
material = "bronze"
file = "bronze.csv"

[[particles]]
material = "glass"
file = "glass.csv"

[[bodies]]
name = "box"
material = "wall"
surface = "{box}"
units = "m"
invert = true
position = [0.00075, 0.0015]

[output]
interval = 1e-7
checkpoint_interval = 0

[[probes]]
name = "relative_height"
type = "relative_height"
materials = ["bronze", "glass"]
interval = 1e-7

[[probes]]
name = "box"
type = "body"
body = "box"
interval = 1e-7
"""

# Every pair that can touch (the scene refuses a missing one); the values
# do not matter: nothing touches.
CONTACTS = "".join(f'[[contacts]]\npair = ["{a}", "{b}"]\nfriction = 0.3\ndamping = 0.048\n\n'
                   for a, b in [("bronze", "bronze"), ("bronze", "glass"), ("glass", "glass"),
                                ("bronze", "wall"), ("glass", "wall")])


def bed(folder, slope):
    """Writes the scene and the two particle files; returns the (y, bronze)
    of every particle."""
    placed = []
    def rows(path, first, count):
        with open(path, "w") as f:
            f.write("x,y,vx,vy,diameter\n")
            for r in range(first, first + count):
                for i in range(64):
                    x = X0 + i * PITCH
                    y = FLOOR + GAP + D / 2 + r * PITCH + slope * (x - X0)
                    f.write(f"{x!r},{y!r},0,0,{D!r}\n")
                    placed.append((y, path.endswith("bronze.csv")))
    rows(os.path.join(folder, "glass.csv"), 0, 3)
    rows(os.path.join(folder, "bronze.csv"), 3, 1)
    with open(os.path.join(folder, "scene.toml"), "w") as f:
        f.write(SCENE.replace("{box}", box).replace("{contacts}", CONTACTS))
    return placed


def analyse(slope):
    with tempfile.TemporaryDirectory() as folder:
        placed = sorted(bed(folder, slope))
        run = subprocess.run([ibdem, "run", os.path.join(folder, "scene.toml"), "--out", os.path.join(folder, "out"),
                              "--quiet"], capture_output=True, text=True)
        assert run.returncode == 0, run.stdout + run.stderr
        out = subprocess.run([sys.executable, tool, os.path.join(folder, "out"), "--frames"], capture_output=True,
                             text=True)
        assert out.returncode == 0, out.stdout + out.stderr
        print(out.stdout)
        with open(os.path.join(folder, "out", "analysis", "probes", "layers.csv")) as f:
            first = next(csv.DictReader(f))
        # A second pass adds nothing, also with frame times past 1 s (9-digit
        # times once made every later frame count twice).
        pvd = os.path.join(folder, "out", "series.pvd")
        with open(pvd) as f:
            text = f.read()
        with open(pvd, "w") as f:
            f.write(re.sub(r'timestep="([^"]+)"', lambda m: f'timestep="{float(m.group(1)) + 1.0000012345678:.17g}"',
                           text))
        os.remove(os.path.join(folder, "out", "analysis", "probes", "layers.csv"))
        for _ in range(2):
            again = subprocess.run([sys.executable, tool, os.path.join(folder, "out"), "--frames"],
                                   capture_output=True, text=True)
            assert again.returncode == 0, again.stdout + again.stderr
        with open(os.path.join(folder, "out", "analysis", "probes", "layers.csv")) as f:
            n_rows = sum(1 for _ in csv.DictReader(f))
        n_frames = text.count("particles_")
        assert n_rows == n_frames and " 0 new" in again.stdout, (n_rows, n_frames, again.stdout)
        dh0 = [line for line in out.stdout.splitlines() if "dh(0)" in line][0]
        quarter = len(placed) // 4
        expected = (sum(b for _, b in placed[-quarter:]) / quarter, sum(b for _, b in placed[:quarter]) / quarter)
        return {k: float(v) for k, v in first.items()}, float(dh0.split()[1]) * 1e-3, expected


def check(name, got, want, tol):
    ok = abs(got - want) <= tol
    print(f"{'ok  ' if ok else 'FAIL'} {name}: {got:.9g} (expected {want:.9g} +- {tol:g})")
    return ok


def appended_frames_still_read():
    """Runs of ibdem 0.4 and older wrote appended frames: the tools read them
    too (a stored fixture frame; its point count from its header)."""
    sys.path.insert(0, os.path.join(source, "tools"))
    from vtu_frames import read_vtu
    path = os.path.join(source, "tests", "render", "fixtures", "bed_2d", "frames", "particles_000002.vtu")
    with open(path) as f:
        text = f.read()
    n = int(re.search(r'NumberOfPoints="(\d+)"', text).group(1))
    a = read_vtu(path, ["Points", "diameter", "material"])
    return ("<AppendedData" in text and n > 0 and len(a["Points"]) == n and len(a["diameter"]) == n
            and all(d > 0 for d in a["diameter"]))


appended = appended_frames_still_read()
print(("ok  " if appended else "FAIL") + " an appended (ibdem 0.4) frame is read")
flat, dh, _ = analyse(0.0)
tilted, _, (top, bottom) = analyse(0.05)
good = appended and all([
    check("flat: t", flat["t"], 0.0, 0.0),
    check("flat: top quarter bronze", flat["top_bronze"], 1.0, 0.0),
    check("flat: bottom quarter bronze", flat["bottom_bronze"], 0.0, 0.0),
    check("flat: surface slope", flat["surface_slope"], 0.0, 1e-9),
    check("flat: gap below the bed (m)", flat["floor_gap"], GAP, 1e-9),
    check("flat: dh(0) (m)", dh, 2 * PITCH, 1e-7),
    check("tilted: top quarter bronze", tilted["top_bronze"], top, 1e-6),
    check("tilted: bottom quarter bronze", tilted["bottom_bronze"], bottom, 1e-6),
    check("tilted: surface slope", tilted["surface_slope"], 0.05 * 8 / 7.875, 1e-6),
    check("tilted: gap below the bed (m)", tilted["floor_gap"], GAP + 2 * PITCH * 0.05, 1e-9),
])
sys.exit(0 if good else 1)
