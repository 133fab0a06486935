#!/usr/bin/env bash
# Quick start, command 1: installs what is needed, builds, and runs the main
# job (scenes/default.toml), then prints its report. Idempotent.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
./build/ibdem run scenes/default.toml --out runs/default
echo "--- runs/default/report.json"
cat runs/default/report.json
