#!/usr/bin/env bash
# Paired 1- vs 2-thread runs of one bed from one checkpoint, under each
# OpenMP wait policy: DEM steps per wall second of each run, and the ratio
# of each pair (docs/results.md, case 3: "passive" makes the per-step
# barriers sleep, and two threads then barely pay).
#
#   bash bench/thread_pairs.sh RUN_DIR SCENE.toml [SECONDS] [REPEATS]
#   bash bench/thread_pairs.sh runs/vibrated_bed_vacuum scenes/vibrated_bed_vacuum.toml 50 2
#
# RUN_DIR must hold a checkpoint (e.g. `bash scripts/run-state.sh restore
# vibrated_bed_vacuum`); it is copied, never written. Each run continues
# for SECONDS of wall time (default 50) and is then interrupted; run it on
# an otherwise idle machine.
set -euo pipefail
src=${1:?RUN_DIR}; scene=${2:?SCENE.toml}; secs=${3:-50}; reps=${4:-2}
ibdem=${IBDEM:-build/ibdem}
[ -f "$src/checkpoint.h5" ] || { echo "thread_pairs: $src/checkpoint.h5 not found" >&2; exit 2; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
t_ckpt=$(python3 -c "import json;print(json.load(open('$src/report.json'))['checkpoint_time'])")
end=$(python3 -c "print($t_ckpt + 1.0)")
rate() {  # policy threads -> DEM steps per wall second
  local d="$work/run"
  rm -rf "$d"; mkdir -p "$d"
  cp "$src"/{checkpoint.h5,report.json,scene.resolved.toml,series.pvd} "$d"/
  cp -r "$src/probes" "$d"/
  local policy=(-u OMP_WAIT_POLICY)
  [ "$1" = unset ] || policy+=("OMP_WAIT_POLICY=$1")
  env "${policy[@]}" timeout -s INT "$secs" "$ibdem" run "$scene" --out "$d" --resume --end-time "$end" --threads "$2" --quiet > "$d.log" 2>&1 || true
  python3 -c "import json;r=json.load(open('$d/report.json'));print('%.0f' % (r['dem_steps_this_run']/r['loop_wall_seconds']))"
}
echo "policy   rep  1 thread  2 threads  ratio   (DEM steps per wall s, $secs s each, from t = $t_ckpt s)"
for policy in passive active unset; do
  for rep in $(seq "$reps"); do
    a=$(rate "$policy" 1); b=$(rate "$policy" 2)
    printf '%-8s %3d  %8s  %9s  %5.2f\n' "$policy" "$rep" "$a" "$b" "$(python3 -c "print($b/$a)")"
  done
done
