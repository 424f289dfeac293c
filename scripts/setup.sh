#!/usr/bin/env bash
# Installs what mpcflow's build needs on Debian 12 and builds Kokkos 3.4.01 (OpenMP + Serial)
# from Debian's trilinos source package into a project-local prefix, reused on later runs.
#   MPCFLOW_WITH_CUDA=1  also build Kokkos CUDA+Serial (sm_80, nvcc from CUDA_HOME, default
#                        /usr/local/cuda) into .deps/kokkos-cuda, with scripts/patches applied
#   Kokkos_ROOT=...      use that Kokkos instead of building one
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
deps=${MPCFLOW_DEPS:-$root/.deps}
mkdir -p "$deps"

packages=(build-essential cmake dpkg-dev libeigen3-dev libtomlplusplus-dev libcli11-dev
          libfmt-dev nlohmann-json3-dev libgtest-dev libbenchmark-dev python3-numpy
          python3-matplotlib)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  [ "$(id -u)" = 0 ] || { echo "setup: missing packages ${missing[*]}; run as root" >&2; exit 1; }
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi

if [ -n "${Kokkos_ROOT:-}" ]; then
  echo "setup: using Kokkos from Kokkos_ROOT=$Kokkos_ROOT"
  exit 0
fi

# Kokkos source: packages/kokkos of Debian's trilinos 13.2.0 (Kokkos 3.4.01).
src="$deps/src/kokkos-3.4.01"
if [ ! -f "$src/CMakeLists.txt" ]; then
  dl="$deps/src/download"
  mkdir -p "$dl"
  if ! ls "$dl"/trilinos_*.orig.tar.gz >/dev/null 2>&1; then
    list=/etc/apt/sources.list.d/mpcflow-deb-src.sources
    if ! grep -rqs '^Types:.*deb-src\|^deb-src' /etc/apt/sources.list /etc/apt/sources.list.d/; then
      [ "$(id -u)" = 0 ] || { echo "setup: need a deb-src line for bookworm; run as root" >&2; exit 1; }
      printf 'Types: deb-src\nURIs: http://deb.debian.org/debian\nSuites: bookworm\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' > "$list"
      apt-get update -qq
    fi
    (cd "$dl" && apt-get source --download-only trilinos >/dev/null 2>&1)
  fi
  tmp="$deps/src/extract.$$"
  mkdir -p "$tmp"
  tar xzf "$dl"/trilinos_*.orig.tar.gz -C "$tmp" --wildcards '*/packages/kokkos/*'
  rm -rf "$src"
  mv "$tmp"/*/packages/kokkos "$src"
  rm -rf "$tmp"
fi

build_kokkos() {  # source, prefix, extra cmake args...
  local source=$1 prefix=$2; shift 2
  [ -f "$prefix/lib/cmake/Kokkos/KokkosConfig.cmake" ] && return 0
  local bdir="$deps/build/$(basename "$prefix")"
  rm -rf "$bdir"
  cmake -S "$source" -B "$bdir" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$prefix" \
        -DCMAKE_CXX_STANDARD=17 -DKokkos_ENABLE_TESTS=OFF -DKokkos_ENABLE_EXAMPLES=OFF "$@" >/dev/null
  cmake --build "$bdir" -j"$(nproc)" >/dev/null
  cmake --install "$bdir" >/dev/null
  rm -rf "$bdir"
}
echo "setup: Kokkos 3.4.01 OpenMP+Serial in $deps/kokkos-openmp"
build_kokkos "$src" "$deps/kokkos-openmp" -DKokkos_ENABLE_OPENMP=ON -DKokkos_ENABLE_SERIAL=ON

[ "${MPCFLOW_WITH_CUDA:-0}" = 1 ] || exit 0
# CUDA: the patched copy of the source builds with nvcc 13 (see the patch's header). The prefix
# records the patch it was built with, so a changed patch rebuilds it.
command -v nvcc >/dev/null || export PATH="${CUDA_HOME:-/usr/local/cuda}/bin:$PATH"
command -v nvcc >/dev/null || {
  echo "setup: no nvcc on PATH or in ${CUDA_HOME:-/usr/local/cuda}/bin; set CUDA_HOME" >&2; exit 1; }
patch_file="$root/scripts/patches/kokkos-3.4.01-cuda13.patch"
cuda_src="$deps/src/kokkos-3.4.01-cuda13"
cuda_prefix="$deps/kokkos-cuda"
patch_sum=$(sha256sum "$patch_file" | cut -d' ' -f1)
if [ "$(cat "$cuda_prefix/mpcflow-patch.sha256" 2>/dev/null)" != "$patch_sum" ]; then
  rm -rf "$cuda_prefix" "$cuda_src"
  cp -a "$src" "$cuda_src"
  patch -s -p1 -d "$cuda_src" < "$patch_file"
fi
echo "setup: Kokkos 3.4.01 CUDA+Serial (sm_80) in $cuda_prefix"
build_kokkos "$cuda_src" "$cuda_prefix" -DCMAKE_CXX_COMPILER="$cuda_src/bin/nvcc_wrapper" \
  -DKokkos_ENABLE_CUDA=ON -DKokkos_ENABLE_CUDA_LAMBDA=ON -DKokkos_ENABLE_SERIAL=ON \
  -DKokkos_ARCH_AMPERE80=ON
echo "$patch_sum" > "$cuda_prefix/mpcflow-patch.sha256"
