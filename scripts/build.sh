#!/usr/bin/env bash
# Set-up (packages, Kokkos) and an incremental build of a preset: default (OpenMP + Serial) into
# build/, or cuda (Kokkos CUDA + Serial, compile and link; runs need a GPU) into build-cuda/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
preset=${1:-default}
[ "$preset" != cuda ] || export MPCFLOW_WITH_CUDA=1
bash scripts/setup.sh
cmake --preset "$preset" >/dev/null
cmake --build --preset "$preset"
