#!/usr/bin/python3
"""Two runs' checkpoints side by side (issue 19, docs/parallel.md): how far
each particle moved apart (by id), every gas field and every body quantity
relative to its largest magnitude. For the same scene run on different
rank counts, from the same start.

    /usr/bin/python3 bench/compare_checkpoints.py RUN_A RUN_B [--ghosts]

Gas fields are compared on the domain's cells and faces only: the ghost
planes around them (their width read from the file: the padded fields
against the linear solver's unpadded warm start) hold what no step reads
on a whole grid and the neighbour's planes on a divided one. --ghosts
compares every stored entry.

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


def ghost_width(gas):
    """The ghost planes around the domain's cells, or None if unknown."""
    if "linear_warm_start" not in gas or "pressure" not in gas:
        return None
    inner, padded = gas["linear_warm_start"].shape, gas["pressure"].shape
    if len(inner) != len(padded) or inner[0] == 0:
        return None
    return (padded[0] - inner[0]) // 2


def interior(name, x, g):
    """The domain's entries of a padded gas field (x fastest: axis k is
    array dimension D - 1 - k); a face field keeps its last face too."""
    if g is None or x.ndim == 0:
        return x
    D = x.ndim
    face = None
    for k, axis in enumerate("xyz"[:D]):
        if "faces_" + axis + "/" in name:
            face = D - 1 - k
    index = tuple(slice(g, x.shape[d] - g + (1 if d == face else 0)) for d in range(D))
    return x[index]


def main(a, b, ghosts=False):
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
            g = None if ghosts or top != "gas" else ghost_width(fa[top])
            if top == "gas":
                print("gas: " + ("every stored entry" if g is None else f"the domain's entries ({g} ghost planes left out)"))
            for name, x in datasets(fa[top]):
                y = fb[top][name][...]
                if x.size == 0:
                    continue
                if top == "gas" and x.shape == fa["gas/pressure"].shape[:x.ndim] and x.ndim == fa["gas/pressure"].ndim:
                    x, y = interior(name, x, g), interior(name, y, g)
                scale = np.abs(x).max()
                if x.shape != y.shape or scale == 0 or "warm_start" in name or "residual" in name:
                    continue  # the solver's own iterates are not state
                worst.append((np.abs(x - y).max() / scale, name))
            worst.sort(reverse=True)
            print(f"{top}: largest relative difference " +
                  ", ".join(f"{name} {d:.3g}" for d, name in worst[:5]))


if __name__ == "__main__":
    args = [x for x in sys.argv[1:] if x != "--ghosts"]
    if len(args) != 2:
        sys.exit(__doc__)
    main(args[0], args[1], ghosts="--ghosts" in sys.argv[1:])
