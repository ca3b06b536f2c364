#!/usr/bin/env bash
# Installs granflow's build and run dependencies from Debian packages. Idempotent: packages already
# present are left alone. Run as root or with sudo.
set -euo pipefail
packages=(build-essential cmake pkg-config git clang-format libpetsc-real-dev libyaml-cpp-dev libgtest-dev
          libgmock-dev libhdf5-mpi-dev openmpi-bin python3 python3-matplotlib python3-numpy python3-yaml
          procps time python3-dev pybind11-dev python3-pybind11 python3-pandas python3-pytest)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${missing[*]}"
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
