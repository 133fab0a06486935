#!/usr/bin/python3
"""Two runs' checkpoints side by side (issue 19, docs/parallel.md): how far
each particle moved apart (by id), every gas field and every body quantity
relative to its largest magnitude. For the same scene run on different
rank counts, from the same start.

    /usr/bin/python3 bench/compare_checkpoints.py RUN_A RUN_B

Needs Debian's python3-h5py (scripts/install-deps.sh installs it).
"""
import sys

import h5py
import numpy as np


def by_id(f, name):
    ids = f["dem/particles/id"][...]
    a = f["dem/particles/" + name][...]
    out = np.empty_like(a)
    out[ids] = a
    return out


def datasets(group, prefix=""):
    for k, v in group.items():
        if isinstance(v, h5py.Group):
            yield from datasets(v, prefix + k + "/")
        elif v.dtype.kind == "f":
            yield prefix + k, v[...]


def main(a, b):
    with h5py.File(a + "/checkpoint.h5", "r") as fa, h5py.File(b + "/checkpoint.h5", "r") as fb:
        ta, tb = fa["run"].attrs["time"], fb["run"].attrs["time"]
        print(f"time {ta:.9g} s and {tb:.9g} s; DEM steps {fa['run'].attrs['steps']} and {fb['run'].attrs['steps']}")
        if "dem" in fa:
            dx = np.abs(by_id(fa, "x") - by_id(fb, "x")).max()
            dv = np.abs(by_id(fa, "v") - by_id(fb, "v")).max()
            vmax = np.abs(by_id(fa, "v")).max()
            print(f"particles: {len(fa['dem/particles/id'])}, largest position difference {dx:.3g} m, "
                  f"velocity {dv:.3g} m/s ({dv / vmax:.3g} of the largest speed)")
        for top in ("gas", "bodies"):
            if top not in fa:
                continue
            worst = []
            for name, x in datasets(fa[top]):
                y = fb[top][name][...]
                if x.size == 0:
                    continue
                scale = np.abs(x).max()
                if x.shape != y.shape or scale == 0 or "warm_start" in name or "residual" in name:
                    continue  # the solver's own iterates are not state
                worst.append((np.abs(x - y).max() / scale, name))
            worst.sort(reverse=True)
            print(f"{top}: largest relative difference " +
                  ", ".join(f"{name} {d:.3g}" for d, name in worst[:5]))


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
