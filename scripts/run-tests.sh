#!/usr/bin/env bash
# Quick start, command 2 (and .ci/run): installs what is needed, builds, and
# runs the default test suite. Long validation runs are behind the ctest
# label "validation": scripts/run-tests.sh -L validation runs them.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install-deps.sh
./scripts/build.sh
cd build
if [ $# -gt 0 ]; then
  ctest --output-on-failure "$@"
else
  ctest --output-on-failure -LE validation
fi
