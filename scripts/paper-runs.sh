#!/usr/bin/env bash
# Runs, or continues, the paper's full scenes (docs/results.md), one after
# the other, each into runs/<scene>/ (or $IBDEM_RUNS/<scene>/):
#
#   bash scripts/paper-runs.sh                      # all six, in the order below
#   bash scripts/paper-runs.sh vibrated_bed_air     # one of them
#   THREADS=1 IBDEM=/path/to/ibdem bash scripts/paper-runs.sh ...
#
# A scene whose folder holds a checkpoint is continued with --resume, so the
# script can be stopped (Ctrl-C, SIGTERM: the run writes its checkpoint) and
# started again any number of times; a completed run is left as it is. A
# scene with no checkpoint in its folder but a saved state in
# run-state/<scene>.tar.xz (scripts/run-state.sh) is restored and continued. After
# each run its frames are rendered and its probes plotted. Needs a build
# (scripts/main-job.sh or cmake --build build).
set -uo pipefail
cd "$(dirname "$0")/.."
IBDEM=${IBDEM:-build/ibdem}
OUT=${IBDEM_RUNS:-runs}
THREADS=${THREADS:-2}
scenes=("$@")
if [ ${#scenes[@]} -eq 0 ]; then
  scenes=(fluidized_tube_static fluidized_tube_oscillating vibrated_bed_air vibrated_bed_vacuum
          pneumatic_conveying_mu005 pneumatic_conveying_mu03)
fi
for name in "${scenes[@]}"; do
  scene=scenes/$name.toml
  dir=$OUT/$name
  [ -f "$scene" ] || { echo "paper-runs: no scene $scene" >&2; exit 2; }
  if [ -f "$dir/report.json" ] && grep -q '"status": "completed"' "$dir/report.json"; then
    echo "paper-runs: $name completed before; kept ($dir)"
    continue
  fi
  resume=()
  if [ ! -f "$dir/checkpoint.h5" ] && [ -f "run-state/$name.tar.xz" ]; then
    IBDEM_RUNS=$OUT bash scripts/run-state.sh restore "$name" || exit 2
  fi
  [ -f "$dir/checkpoint.h5" ] && resume=(--resume)
  # A run that failed before its first checkpoint starts again from scratch.
  [ ${#resume[@]} -eq 0 ] && [ -d "$dir" ] && resume=(--overwrite)
  echo "paper-runs: $name -> $dir ${resume[*]}"
  "$IBDEM" run "$scene" --out "$dir" --threads "$THREADS" --quiet "${resume[@]}"
  rc=$?
  if [ $rc -eq 130 ]; then echo "paper-runs: interrupted; run again to continue"; exit 130; fi
  if [ $rc -ne 0 ]; then echo "paper-runs: $name failed (exit $rc), see $dir/report.json" >&2; continue; fi
  "$IBDEM" render "$dir" --all > /dev/null || echo "paper-runs: rendering $name failed" >&2
  "$IBDEM" plot "$dir" > /dev/null || echo "paper-runs: plotting $name failed" >&2
done
