#!/usr/bin/env python3
"""docs/checkpoints.md's h5py example, run as written on a fresh checkpoint,
and the layout it promises (test tools_checkpoint_h5py).

    python3 checkpoint_h5py_test.py IBDEM_BINARY SOURCE_DIR

Runs tests/restart/restart_3d.toml (300 particles, 8 x 6 x 6 gas cells,
bodies) to 1 ms, then:
- executes the docs' code block (the indented block starting
  "import h5py") with `folder` set to the run folder: it must run;
- single values are attributes (run/time: the first whole DEM step at or
  past 1 ms, steps x DEM step), arrays have their natural shapes:
  N and N x 3 per particle with N = 300, every gas field (6+4) x (6+4) x
  (8+4) with ghost_layers 2, interior_cells [6, 6, 8], axes "z y x";
- the resolved scene text equals scene.resolved.toml byte for byte.
"""
import os
import re
import subprocess
import sys
import tempfile

import h5py  # Debian's python3-h5py (scripts/install-deps.sh)

ibdem, src = sys.argv[1], sys.argv[2]
failures = []


def check(ok, what):
    if not ok:
        failures.append(what)
        print("FAIL:", what)


with tempfile.TemporaryDirectory() as tmp:
    folder = os.path.join(tmp, "run")
    scene = os.path.join(src, "tests", "restart", "restart_3d.toml")
    r = subprocess.run([ibdem, "run", scene, "--out", folder, "--quiet", "--end-time", "1e-3"],
                       capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit("ibdem run failed: " + r.stdout + r.stderr)

    doc = open(os.path.join(src, "docs", "checkpoints.md")).read()
    m = re.search(r"\n((?:    import h5py.*\n)(?:(?:    .*)?\n)*)", doc)
    check(m is not None, "docs/checkpoints.md has an indented h5py example")
    if m:
        code = "\n".join(line[4:] for line in m.group(1).splitlines())
        exec(compile(code, "docs/checkpoints.md", "exec"), {"folder": folder})

    with h5py.File(os.path.join(folder, "checkpoint.h5"), "r") as f:
        run = f["run"].attrs
        t, dt, steps = run["time"], run["dem_time_step"], run["steps"]
        # the run ends at the first whole DEM step at or past 1 ms
        check(1e-3 <= t < 1e-3 + dt and abs(t - steps * dt) < 1e-15, f"run/time attribute {t}: the step past 1 ms")
        check(f.attrs["_format"].decode() == "ibdem checkpoint 3", "root attribute _format")
        n = 300
        check(f["dem/particles/radius"].shape == (n,), f"radius shape {f['dem/particles/radius'].shape}")
        for k in ("x", "v", "w"):
            check(f["dem/particles/" + k].shape == (n, 3), f"{k} shape {f['dem/particles/' + k].shape}")
        ids = sorted(f["dem/particles/id"][...].tolist())
        check(ids == list(range(n)), "particle ids 0 .. N-1")
        grid_fields = []
        f.visititems(lambda name, o: grid_fields.append(name)
                     if isinstance(o, h5py.Dataset) and "ghost_layers" in o.attrs else None)
        check(len(grid_fields) >= 8 + 9 * 3, f"{len(grid_fields)} gas fields carry their grid shape")
        for name in grid_fields:
            d = f[name]
            if name == "gas/linear_warm_start":
                continue
            if d.size == 0:  # a body-only field would be empty without bodies; this scene has bodies
                check(False, f"{name} is empty in a scene with bodies")
                continue
            check(d.shape == (10, 10, 12), f"{name} shape {d.shape}")
            check(int(d.attrs["ghost_layers"]) == 2, f"{name} ghost_layers")
            check(list(d.attrs["interior_cells"]) == [6, 6, 8], f"{name} interior_cells {list(d.attrs['interior_cells'])}")
            check(d.attrs["axes"].decode() == "z y x", f"{name} axes")
        warm = f["gas/linear_warm_start"]
        check(warm.shape == (6, 6, 8) and int(warm.attrs["ghost_layers"]) == 0, "warm start on the interior cells")
        check(f["gas/faces_x/velocity"].attrs["location"].decode().startswith("x faces"), "face location")
        scene_text = f["run/scene"][()]
        resolved = open(os.path.join(folder, "scene.resolved.toml"), "rb").read()
        check(scene_text == resolved, "run/scene equals scene.resolved.toml")

if failures:
    sys.exit(f"{len(failures)} failures")
print("checkpoint.h5 reads as documented")
