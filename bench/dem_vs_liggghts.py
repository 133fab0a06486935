#!/usr/bin/env python3
"""Side-by-side DEM benchmark: ibdem against Debian's LIGGGHTS on the shared
workloads W1-W3 (../shared/bench), run alternately in the same session.

Prints particle-steps per second (medians of --repeats runs) and the ratios
ibdem / LIGGGHTS (one thread / one rank) and ibdem 2 threads / 1 thread.

    python3 bench/dem_vs_liggghts.py --ibdem build/ibdem --repeats 3

LIGGGHTS throughput = particles x timed steps / its last "Loop time";
ibdem throughput = report.json particle_steps_per_second (the whole time
loop, including the steps LIGGGHTS leaves untimed).
"""
import argparse
import json
import os
import platform
import re
import shutil
import statistics
import subprocess
import sys
import tempfile

WORKLOADS = {
    # name: (LIGGGHTS input, ibdem scene, particles, timed LIGGGHTS steps)
    "W1": ("lig_w1.in", "w1.toml", 10000, 5000),
    "W2": ("lig_w2.in", "w2.toml", 10000, 8000),
    "W3": ("lig_w3.in", "w3.toml", 3000, 50000),
}


def run_liggghts(workdir, infile, particles, steps, ranks):
    cmd = ["liggghts", "-in", infile, "-var", "px", str(ranks), "-log", "none"]
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--bind-to", "core", "-np", str(ranks)] + cmd
    out = subprocess.run(cmd, cwd=workdir, capture_output=True, text=True, check=True).stdout
    loops = re.findall(r"Loop time of ([0-9.eE+-]+)", out)
    return particles * steps / float(loops[-1])


def run_ibdem(binary, scene, threads, outdir):
    subprocess.run([binary, "run", scene, "--threads", str(threads), "--quiet", "--overwrite", "--out", outdir],
                   capture_output=True, text=True, check=True)
    with open(os.path.join(outdir, "report.json")) as f:
        return json.load(f)["particle_steps_per_second"]


def machine():
    model = ""
    try:
        with open("/proc/cpuinfo") as f:
            m = re.search(r"model name\s*:\s*(.*)", f.read())
            model = m.group(1) if m else ""
    except OSError:
        pass
    return f"{platform.node()}: {model}, {os.cpu_count()} cores"


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ibdem", default=os.path.join(here, "..", "build", "ibdem"))
    ap.add_argument("--shared", default=os.path.join(here, "..", "..", "shared", "bench"))
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--workloads", default="W1,W2,W3")
    ap.add_argument("--no-liggghts", action="store_true", help="time ibdem alone")
    args = ap.parse_args()
    binary = os.path.abspath(args.ibdem)
    have_lig = shutil.which("liggghts") is not None and not args.no_liggghts
    have_mpi = shutil.which("mpirun") is not None
    tmp = tempfile.mkdtemp(prefix="ibdem-bench-")
    lig_dir = os.path.join(tmp, "liggghts")
    ib_dir = os.path.join(tmp, "ibdem")
    shutil.copytree(os.path.join(args.shared, "liggghts"), lig_dir)
    shutil.copytree(os.path.join(args.shared, "ibdem"), ib_dir)
    print(f"machine: {machine()}")
    print(f"ibdem: {binary}; repeats: {args.repeats}; LIGGGHTS: {'yes' if have_lig else 'not installed'}")
    rows = []
    for name in args.workloads.split(","):
        infile, scene, n, steps = WORKLOADS[name]
        r = {"lig1": [], "lig2": [], "ib1": [], "ib2": []}
        for k in range(args.repeats):  # alternate the codes, so that noise hits both
            if have_lig:
                r["lig1"].append(run_liggghts(lig_dir, infile, n, steps, 1))
            r["ib1"].append(run_ibdem(binary, os.path.join(ib_dir, scene), 1, os.path.join(tmp, f"{name}_1")))
            if have_lig and have_mpi:
                r["lig2"].append(run_liggghts(lig_dir, infile, n, steps, 2))
            r["ib2"].append(run_ibdem(binary, os.path.join(ib_dir, scene), 2, os.path.join(tmp, f"{name}_2")))
            print(f"  {name} run {k + 1}: " + ", ".join(f"{key} {v[-1]:.3g}" for key, v in r.items() if v),
                  flush=True)
        med = {key: statistics.median(v) if v else float("nan") for key, v in r.items()}
        rows.append((name, med))
    print()
    print("| workload | LIGGGHTS 1 rank | LIGGGHTS 2 ranks | ibdem 1 thread | ibdem 2 threads | "
          "ibdem/LIGGGHTS (1) | ibdem/LIGGGHTS (2) | ibdem 2 thr / 1 thr |")
    print("|---|---|---|---|---|---|---|---|")
    for name, m in rows:
        print(f"| {name} | {m['lig1']:.3g} | {m['lig2']:.3g} | {m['ib1']:.3g} | {m['ib2']:.3g} | "
              f"{m['ib1'] / m['lig1']:.2f} | {m['ib2'] / m['lig2']:.2f} | {m['ib2'] / m['ib1']:.2f} |")
    print("\n(particle-steps per second, medians; targets: ibdem/LIGGGHTS >= 1.5 on one thread, "
          "2 thr / 1 thr >= 1.8)")
    shutil.rmtree(tmp, ignore_errors=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
