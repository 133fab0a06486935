#!/usr/bin/env bash
# A 1e6-particle 3-D bed (issue 19, docs/parallel.md): W1's settled 10,000
# spheres (../shared/bench/ibdem/w1.csv) tiled 10 x 10 across the periodic
# x and y (31.5 x 31.5 x 4 mm), 200 DEM steps; the peak memory of every
# rank (GNU time's maximum resident set) and the stepping loop's
# particle-steps per second, on 1 and on 2 ranks.
#
#   bash bench/bed_1e6.sh [RANKS...]      # default: 1 2
#
# Run it on an otherwise idle machine.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
ibdem=$(realpath "${IBDEM:-$here/../build/ibdem}")
w1=$(realpath "${W1:-$here/../../shared/bench/ibdem}")
work=${WORK:-$(mktemp -d)}
mkdir -p "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
if [ ! -s "$work/bed_1e6.csv" ]; then
  python3 - "$w1/w1.csv" "$work/bed_1e6.csv" <<'PY'
import sys
rows = [l for l in open(sys.argv[1]) if l[0].isdigit() or l[0] == "-"]
L = 3.15e-3
with open(sys.argv[2], "w") as out:
    out.write("x,y,z,vx,vy,vz,diameter\n")
    for i in range(10):
        for j in range(10):
            for l in rows:
                c = l.strip().split(",")
                out.write(f"{float(c[0]) + i * L!r},{float(c[1]) + j * L!r},{c[2]},{c[3]},{c[4]},{c[5]},{c[6]}\n")
PY
fi
sed -e 's/name = "bench_w1"/name = "bench_bed_1e6"/' -e 's/upper = \[3.15e-3, 3.15e-3, 4.0e-3\]/upper = [3.15e-2, 3.15e-2, 4.0e-3]/' \
    -e 's/end_time = 1.2e-4/end_time = 4e-6/' -e "s#file = \"w1.csv\"#file = \"$work/bed_1e6.csv\"#" \
    "$w1/w1.toml" > "$work/bed_1e6.toml"
for np in "${@:-1 2}"; do
  for n in $np; do
    rm -rf "$work/run$n"
    if [ "$n" = 1 ]; then
      /usr/bin/time -f "rank peak %M kB" "$ibdem" run "$work/bed_1e6.toml" --out "$work/run$n" --threads 1 --quiet 2> "$work/time$n.log"
    else
      mpirun --oversubscribe --bind-to core -np "$n" /usr/bin/time -f "rank peak %M kB" "$ibdem" run "$work/bed_1e6.toml" \
        --out "$work/run$n" --threads 1 --quiet 2> "$work/time$n.log"
    fi
    python3 - "$work" "$n" <<'PY'
import json, re, sys
work, n = sys.argv[1], sys.argv[2]
peaks = [int(k) for k in re.findall(r"rank peak (\d+) kB", open(f"{work}/time{n}.log").read())]
r = json.load(open(f"{work}/run{n}/report.json"))
N = r["particles"]
print(f"{n} rank(s): {r['particle_steps_per_second']:.3g} particle-steps/s, peaks "
      + " + ".join(f"{p / 1024:.0f}" for p in sorted(peaks)) + f" MB, {sum(peaks) * 1024 / N / 1000:.2f} kB per particle")
PY
  done
done
