#!/usr/bin/env bash
# Keeps a long run's restart state in the repository, so that a run longer
# than one machine's lifetime continues on the next machine (docs/results.md):
#
#   bash scripts/run-state.sh save vibrated_bed_air      # runs/<scene> -> run-state/<scene>.tar.xz
#   bash scripts/run-state.sh restore vibrated_bed_air   # run-state/<scene>.tar.xz -> runs/<scene>
#
# The archive holds what `ibdem run --resume` needs and what the analyses
# read: checkpoint.h5, probes/*.csv, gas_steps.csv, series.pvd,
# scene.resolved.toml, report.json and analysis/ (series the tools in tools/
# derived from frames, e.g. the layer fractions of segregation_analysis.py
# --frames, merged piece by piece). Frames are left out (they are large;
# a resumed run writes the frames from its checkpoint on, and the renders
# made from earlier frames are committed under renders/). scripts/paper-runs.sh
# restores a scene by itself when runs/<scene> has no checkpoint. Set
# IBDEM_RUNS for another runs folder, as for paper-runs.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
OUT=${IBDEM_RUNS:-runs}
usage() { echo "usage: $0 save|restore SCENE" >&2; exit 2; }
[ $# -eq 2 ] || usage
action=$1 name=$2
archive=run-state/$name.tar.xz
dir=$OUT/$name
case $action in
  save)
    [ -f "$dir/checkpoint.h5" ] || { echo "run-state: $dir/checkpoint.h5: missing, nothing to save" >&2; exit 2; }
    mkdir -p run-state
    files=()
    for f in checkpoint.h5 probes gas_steps.csv series.pvd scene.resolved.toml report.json analysis; do
      [ -e "$dir/$f" ] && files+=("$f")
    done
    tar -C "$dir" -cJf "$archive.tmp" "${files[@]}"
    mv "$archive.tmp" "$archive"
    echo "run-state: $archive ($(du -h "$archive" | cut -f1)) from $dir"
    ;;
  restore)
    [ -f "$archive" ] || { echo "run-state: $archive: missing" >&2; exit 2; }
    if [ -f "$dir/checkpoint.h5" ]; then
      echo "run-state: $dir/checkpoint.h5 exists; not overwritten (remove $dir to restore)" >&2
      exit 2
    fi
    mkdir -p "$dir"
    tar -C "$dir" -xJf "$archive"
    echo "run-state: $dir restored from $archive"
    ;;
  *) usage ;;
esac
