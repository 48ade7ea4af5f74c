#!/usr/bin/env bash
# Installs the Debian 12 packages cmglab needs, if any is missing (run as root).
set -euo pipefail
packages=(build-essential cmake ninja-build pkg-config libeigen3-dev coinor-libipopt-dev libnlopt-cxx-dev
  libceres-dev libgtest-dev libbenchmark-dev libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  python3-matplotlib pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-dev
  slurm-wlm munge clang-14 libclang-rt-14-dev llvm-14)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
