#!/usr/bin/python3
"""The void fraction of the annulus around a 2-D scene's circular body
(issue 21, item 3; docs/gas.md "Coupling next to bodies"): its exact
geometric value against what the gas and the drag law see, from a run's
checkpoint.

    /usr/bin/python3 bench/annulus_void_fraction.py RUN [THICKNESS]

RUN's scene: 2-D, one body that is a circle (the static tube: its centre
from the checkpoint, its radius from the scene's [[bodies]] or --radius),
the particles spheres in the slab of the scene's depth. THICKNESS: the
annulus (default 0.8 mm, the paper's and the probe's). Prints
- exact: 1 - (volume of the spheres inside the annulus, each sphere cut
  by it, on a 2-D grid of 1/40 of the smallest diameter) / (annulus area x
  depth): the geometric truth;
- probe: the annulus_void_fraction probe's reading (particles counted
  whole by their centres);
- gas: the particle volume the coupling put into cells, each cell's share
  taken as uniform over its fluid part (fluid weights) or over the whole
  cell (0.4's whole-cell weights), integrated over the annulus;
- drag: the real void fraction (Eq. 20) the drag law reads at the centres
  of the particles in the annulus, their mean and lowest, and how many
  read the 0.05 floor.
alpha is recomputed from Eqs. 25-27 for a circle (the STL's facets lie
within 1 um of it).
Needs Debian's python3-h5py (scripts/install-deps.sh installs it).
"""
import math
import sys

import h5py
import numpy as np

G = 2  # ghost layers (gas/grid.hpp kGhost)


def main(run, thickness=0.8e-3, radius=None):
    with h5py.File(run + "/checkpoint.h5", "r") as f:
        scene = f["run/scene"][()]
        scene = scene.decode() if isinstance(scene, bytes) else str(scene)
        x = f["dem/particles/x"][...][:, :2]
        r = f["dem/particles/radius"][...]
        eps_e = f["gas/void_fraction"][...]
        body = next(iter(f["bodies"].values()))  # the scene's one body
        c = np.asarray(body["position"][...]).reshape(-1)[:2]
    vals = {}
    section = ""
    for line in scene.splitlines():
        line = line.split("#")[0].strip()
        if line.startswith("["):
            section = line
            continue
        if "=" in line:
            k, v = [s.strip() for s in line.split("=", 1)]
            vals.setdefault(section, {})[k] = v
    lo = eval(vals["[domain]"]["lower"])
    hi = eval(vals["[domain]"]["upper"])
    depth = float(vals["[domain]"]["depth"])
    n = eval(vals["[gas]"]["cells"])
    mode = vals["[gas]"].get("coupling_at_bodies", "cell").strip("'\"")
    R = radius if radius is not None else 2.5e-3
    h = [(hi[a] - lo[a]) / n[a] for a in range(2)]
    d_cell = math.sqrt(h[0] * h[1])
    m = [n[0] + 2 * G, n[1] + 2 * G]
    eps_e = eps_e.reshape(m[1], m[0])[G:G + n[1], G:G + n[0]]  # [j, i]
    xc = lo[0] + (np.arange(n[0]) + 0.5) * h[0]
    yc = lo[1] + (np.arange(n[1]) + 0.5) * h[1]
    X, Y = np.meshgrid(xc, yc)
    dx, dy = X - c[0], Y - c[1]
    rho = np.hypot(dx, dy)
    lam = (np.abs(dx) + np.abs(dy)) / np.maximum(rho, 1e-30)  # Eq. 26
    sig = 0.05 * (1 - lam ** 2) + 0.3  # Eq. 27
    alpha = 0.5 * (1 - np.tanh((rho - R) / (sig * lam * d_cell)))  # Eq. 25
    ac = np.minimum(alpha, 0.95)
    eps_real = np.clip((eps_e - ac) / (1 - ac), 0.05, 1)  # Eq. 20

    def in_annulus(px, py):
        q = np.hypot(px - c[0], py - c[1])
        return (q >= R) & (q <= R + thickness)

    # Exact: each sphere's volume inside the annulus, on a fine 2-D grid.
    s = 2 * r.min() / 40
    offs = np.arange(-r.max() + s / 2, r.max(), s)
    OX, OY = np.meshgrid(offs, offs)
    v_exact = 0.0
    near = np.abs(np.hypot(x[:, 0] - c[0], x[:, 1] - c[1]) - R - thickness / 2) <= thickness / 2 + r
    for (px, py), ri in zip(x[near], r[near]):
        q2 = OX ** 2 + OY ** 2
        inside = q2 < ri * ri
        chord = 2 * np.sqrt(np.where(inside, ri * ri - q2, 0.0))  # the sphere's thickness through the slab
        v_exact += (chord * in_annulus(px + OX, py + OY)).sum() * s * s
    area = math.pi * ((R + thickness) ** 2 - R ** 2)
    vol = area * depth
    whole = in_annulus(x[:, 0], x[:, 1])
    v_probe = (4 / 3 * math.pi * r[whole] ** 3).sum()

    # Gas: each cell's particle volume spread over its fluid part (or whole
    # cell), the annulus share of that part by sub-sampling the cell.
    k = 16
    sub = (np.arange(k) + 0.5) / k - 0.5
    v_gas = 0.0
    vc = h[0] * h[1] * depth
    for j in range(n[1]):
        for i in range(n[0]):
            if abs(rho[j, i] - R - thickness / 2) > thickness / 2 + 2 * d_cell:
                continue
            vp = (1 - eps_e[j, i]) * vc  # the particle volume in the cell (Eq. 14)
            if vp <= 0:
                continue
            SX, SY = np.meshgrid(xc[i] + sub * h[0], yc[j] + sub * h[1])
            q = np.hypot(SX - c[0], SY - c[1])
            w = 0.5 * (1 - np.tanh((q - R) / (sig[j, i] * lam[j, i] * d_cell)))  # alpha at the sub-points
            part = (1 - w) if mode == "fluid" else np.ones_like(w)
            share = (part * ((q >= R) & (q <= R + thickness))).sum() / part.sum()
            v_gas += vp * share

    # Drag: eps_real gathered at the annulus particles (hat weights, as the coupling).
    def gather(field, px, py):
        sx = (px - lo[0]) / h[0] - 0.5
        sy = (py - lo[1]) / h[1] - 0.5
        i0, j0 = int(math.floor(sx)), int(math.floor(sy))
        tx, ty = sx - i0, sy - j0
        tot = wsum = 0.0
        for di, wx in ((0, 1 - tx), (1, tx)):
            for dj, wy in ((0, 1 - ty), (1, ty)):
                ii = (i0 + di) % n[0]
                jj = min(max(j0 + dj, 0), n[1] - 1)
                w = wx * wy * ((1 - alpha[jj, ii]) if mode == "fluid" else 1.0)
                tot += w * field[jj, ii]
                wsum += w
        return tot / wsum

    felt = np.array([gather(eps_real, px, py) for px, py in x[whole]])
    print(f"{run}: coupling_at_bodies = {mode}; annulus {thickness * 1e3:g} mm around r = {R * 1e3:g} mm "
          f"at ({c[0]:g}, {c[1]:g}), {whole.sum()} particle centres in it")
    print(f"  exact (spheres cut by the annulus) {1 - v_exact / vol:.4f}")
    print(f"  probe (whole spheres by centre)    {1 - v_probe / vol:.4f}")
    print(f"  gas (cells' particle volume)       {1 - v_gas / vol:.4f}")
    print(f"  drag law at the annulus particles  mean {felt.mean():.4f}, lowest {felt.min():.4f}, "
          f"{(felt <= 0.0501).sum()} at the 0.05 floor")
    floor_cells = int(((eps_e - ac) / (1 - ac) < 0.05).sum())
    print(f"  cells with Eq. 20 below the floor: {floor_cells}")


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    main(sys.argv[1], float(sys.argv[2]) if len(sys.argv) > 2 else 0.8e-3)
