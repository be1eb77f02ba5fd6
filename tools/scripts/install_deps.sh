#!/usr/bin/env bash
# Installs the Debian 12 packages peribeam builds, tests and renders with, when they are missing.
# Does nothing when everything is present; uses sudo when not root. Safe to run repeatedly.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libsuitesparse-dev libopenblas-dev libspectra-dev
  libgmsh-dev gmsh libcgal-dev libgmp-dev libmpfr-dev
  libvtk9-dev libyaml-cpp-dev nlohmann-json3-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libpetsc-real-dev openmpi-bin
  xvfb xauth libgl1-mesa-dri
  clang-format python3 python3-yaml
)
# Optional extras (the CalculiX references): PERIBEAM_EXTRA_PACKAGES="calculix-ccx".
if [[ -n "${PERIBEAM_EXTRA_PACKAGES:-}" ]]; then
  read -r -a extra <<<"${PERIBEAM_EXTRA_PACKAGES}"
  packages+=("${extra[@]}")
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi

echo "peribeam: installing missing Debian packages: ${missing[*]}"
sudo_cmd=()
if [[ $(id -u) -ne 0 ]]; then
  if command -v sudo >/dev/null 2>&1; then
    sudo_cmd=(sudo)
  else
    echo "peribeam: not root and no sudo; please install: ${missing[*]}" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"

# SuiteSparse must run on OpenBLAS, not the reference BLAS (7x slower supernodal Cholesky).
if command -v update-alternatives >/dev/null 2>&1; then
  for lib in libblas.so.3 liblapack.so.3; do
    target=$(update-alternatives --list "${lib}-x86_64-linux-gnu" 2>/dev/null | grep -m1 openblas || true)
    if [[ -n "$target" ]]; then
      "${sudo_cmd[@]}" update-alternatives --set "${lib}-x86_64-linux-gnu" "$target" >/dev/null
    fi
  done
fi
