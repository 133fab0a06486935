#!/usr/bin/env bash
# Quick start, command 1: installs what is needed, builds, and runs the main
# job (scenes/default.toml), renders its last frame headless (OSMesa), then
# prints its report. Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
./build/ibdem run scenes/default.toml --out runs/default --overwrite   # the main job replaces its last run
./build/ibdem render runs/default --width 1280 --height 720
echo "--- runs/default/report.json"
cat runs/default/report.json
