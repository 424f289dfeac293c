#!/usr/bin/env bash
# Set-up (packages, Kokkos) and an incremental build of the default preset into build/.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
cd "$root"
bash scripts/setup.sh
cmake --preset default >/dev/null
cmake --build --preset default
