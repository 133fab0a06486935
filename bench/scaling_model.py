#!/usr/bin/env python3
"""Where strong and weak scaling of ibdem's MPI split would stop at 64-4096
ranks (docs/scaling.md): a model, not a measurement. Its inputs:

measured here (docs/parallel.md, bench/rank_pairs.sh, the decomposition
line of `mpirun -np N ibdem run`):
  c_dem   DEM cost per particle-step on one core: 1 / 7.3e6 s (W1, d = 100 um)
  ghosts  particles within the ghost width gw = 2 R_max + skin = 2.3 d of a cut
          (W1: 720 per cut face of 3.15 x 4 mm at 2 ranks, as the model's
          n * area * gw = 1.15e12 * 1.26e-5 * 2.3e-4 = 3,300 for a full
          dense layer; W1's bed fills 1/4.5 of its box height)
  bytes   72 per ghost per step (x, v, w as doubles, 3-D)
  c_gas   gas cost per cell and pressure iteration on one core: 185 ns
          (docs/benchmarks.md, 3-D multigrid), 3 iterations a gas step, one
          gas step per 2,500 DEM steps (the paper's 5e-5 s over 2e-8 s)
published (InfiniBand EDR, e.g. Mellanox ConnectX-5 data sheets and the
OSU micro-benchmarks): latency alpha = 1.0 us, bandwidth beta = 12 GB/s;
an allreduce of one double ~ 2 alpha log2(P).

Per DEM step and rank:
  compute = (N/P + g/2) c_dem         (pairs with ghosts are computed on both sides)
  halo    = k (alpha + 72 g / k / beta)   k = 2 neighbours (slabs), 6 (3-D blocks, staged)
  global  = 2 allreduce + 2 broadcast = 4 * 2 alpha log2 P
  gas     = [cells/P * 3 * c_gas + 3 * levels * (6 alpha + 2 * 2 alpha log2 P)] / 2500
efficiency = (N c_dem / P) / (compute + halo + global + gas)
"""
import math

c_dem = 1 / 7.3e6
d = 100e-6
gw = 2.3 * d
n = 0.6 / (math.pi / 6 * d**3)  # particles per m^3 in a dense bed
alpha, beta = 1.0e-6, 12e9
c_gas, sub = 185e-9, 2500


def step(N, P, cells, split):
    V = N / n
    if split == "slab":  # a cube cut into P slabs
        L = V ** (1 / 3)
        if L / P < 2 * gw:
            return None
        g = 2 * n * L * L * gw
        k = 2
    else:  # P cubes
        a = (V / P) ** (1 / 3)
        g = n * ((a + 2 * gw) ** 3 - a**3)
        k = 6
    compute = (N / P + g / 2) * c_dem
    halo = k * alpha + 72 * g / beta
    glob = 4 * 2 * alpha * math.log2(max(P, 2))
    levels = max(1, int(math.log2((cells / P) ** (1 / 3))) + 1)
    gas = (cells / P * 3 * c_gas + 3 * levels * (6 * alpha + 4 * alpha * math.log2(max(P, 2)))) / sub
    t = compute + halo + glob + gas
    return t, N * c_dem / P / t, g


print("strong scaling: 1e7 particles, 1e7 cells (a cube)")
print(f"{'P':>6} {'split':>6} {'ghosts/rank':>12} {'ms/step':>9} {'efficiency':>10}")
for split in ("slab", "block"):
    for P in (2, 8, 64, 256, 1024, 4096):
        r = step(1e7, P, 1e7, split)
        if r is None:
            print(f"{P:>6} {split:>6} {'slabs thinner than 2 gw':>34}")
            continue
        t, e, g = r
        print(f"{P:>6} {split:>6} {g:>12.0f} {t * 1e3:>9.3f} {e:>10.2f}")
print("weak scaling: 1e5 particles and 1e5 cells per rank (blocks)")
for P in (64, 256, 1024, 4096):
    t, e, g = step(1e5 * P, P, 1e5 * P, "block")
    print(f"{P:>6} {'block':>6} {g:>12.0f} {t * 1e3:>9.3f} {e:>10.2f}")
