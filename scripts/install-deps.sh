#!/usr/bin/env bash
# Installs the Debian 12 packages that ibdem's build, tests, renders and
# benchmarks need. Idempotent: a second run only checks.
# Never installs paraview / python3-paraview: they conflict with libvtk9-dev.
set -euo pipefail
pkgs=(
  build-essential cmake pkg-config
  libvtk9-dev libeigen3-dev libhdf5-dev libcgal-dev libgmp-dev libmpfr-dev
  libosmesa6-dev libegl-dev libgl-dev libopengl-dev libegl-mesa0
  catch2 libtomlplusplus-dev
  libopenmpi-dev openmpi-bin libhypre-dev   # MPI and hypre: the gas's multigrid, domain decomposition
  python3   # tools/ (the analyses of docs/results.md) and their test
  python3-h5py   # the test that docs/checkpoints.md's h5py example reads a checkpoint
)
# Optional: LIGGGHTS for the side-by-side benchmark, ffmpeg for MP4 movies.
optional=(liggghts ffmpeg)

missing=()
for p in "${pkgs[@]}" ${IBDEM_WITH_OPTIONAL:+"${optional[@]}"}; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
