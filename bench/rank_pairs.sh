#!/usr/bin/env bash
# MPI ranks against threads on one DEM workload (issue 19): the same scene
# as 1 rank x 1 thread, 2 ranks x 1 thread and 1 rank x 2 threads, in turn,
# REPEATS times; the stepping loop's particle-steps per second from each
# run's report.json (loop_wall_seconds: as LIGGGHTS's "Loop time", without
# the start-up of mpirun and of the scene) and the whole process's wall
# time; medians and the ratios of the medians. With gas, also the gas
# step's share of the loop and its linear solves (report.json timings).
#
#   bash bench/rank_pairs.sh SCENE.toml [REPEATS]
#   bash bench/rank_pairs.sh ../shared/bench/ibdem/w1.toml 5
#   IBDEM_ARGS="--set gas.time_step=1e-6" bash bench/rank_pairs.sh bench/w2_gas.toml 3
#
# Run it on an otherwise idle machine (2 cores: the 2-way runs use both).
set -euo pipefail
scene=${1:?SCENE.toml}; reps=${2:-5}
ibdem=$(realpath "${IBDEM:-build/ibdem}")
scene=$(realpath "$scene")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
run() {  # name ranks threads -> "loop_rate whole_wall"
  local d="$work/$1" t0 t1
  t0=$(date +%s.%N)
  if [ "$2" = 1 ]; then
    "$ibdem" run "$scene" --out "$d" --overwrite --threads "$3" --quiet ${IBDEM_ARGS:-} > "$d.log" 2>&1
  else
    mpirun --oversubscribe --bind-to core -np "$2" "$ibdem" run "$scene" --out "$d" --overwrite --threads "$3" --quiet ${IBDEM_ARGS:-} > "$d.log" 2>&1
  fi
  t1=$(date +%s.%N)
  python3 -c "import json;r=json.load(open('$d/report.json'));t=r['timings'];print(r['particle_steps_per_second'], $t1 - $t0, t['gas'], t.get('gas_phases', {}).get('linear_solver', 0))"
}
declare -a r11 r21 r12
for k in $(seq "$reps"); do
  r11+=("$(run a 1 1)"); r21+=("$(run b 2 1)"); r12+=("$(run c 1 2)")
done
python3 - "$reps" "${r11[@]}" "${r21[@]}" "${r12[@]}" <<'PY'
import statistics as st, sys
n = int(sys.argv[1]); v = sys.argv[2:]
rows = [[tuple(map(float, s.split())) for s in v[i * n:(i + 1) * n]] for i in range(3)]
names = ["1 rank x 1 thread", "2 ranks x 1 thread", "1 rank x 2 threads"]
med = [(st.median(r[0] for r in x), st.median(r[1] for r in x)) for x in rows]
for name, x, (rate, wall) in zip(names, rows, med):
    print(f"{name:20s} loop {rate:10.4g} particle-steps/s (min {min(r[0] for r in x):.4g}, max {max(r[0] for r in x):.4g})"
          f"  whole process {wall:6.2f} s")
print(f"2 ranks / 1 rank: loop {med[1][0] / med[0][0]:.3f}, whole process {med[0][1] / med[1][1]:.3f}")
print(f"1 rank x 2 threads / 1 rank: loop {med[2][0] / med[0][0]:.3f}, whole process {med[0][1] / med[2][1]:.3f}")
print(f"2 ranks x 1 thread / 1 rank x 2 threads: loop {med[1][0] / med[2][0]:.3f}")
if any(r[2] > 0 for x in rows for r in x):  # with gas: rank 0's gas step and its linear solves, s
    for name, x in zip(names, rows):
        print(f"{name:20s} gas {st.median(r[2] for r in x):8.3f} s, of it linear solves {st.median(r[3] for r in x):8.3f} s")
PY
