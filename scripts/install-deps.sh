#!/usr/bin/env bash
# Installs the Debian 12 packages SoftImpact builds, tests and plots with. Idempotent: packages
# already present are left alone. Needs root (CI and the developer machines run as root).
set -euo pipefail
pkgs=(build-essential cmake libdeal.ii-dev libeigen3-dev libgtest-dev googletest petsc-dev
      libopenmpi-dev openmpi-bin python3-matplotlib python3-numpy)
# Optional peer for the side-by-side benchmark: set SOFTIMPACT_WITH_LAMMPS=1 to install it.
if [ "${SOFTIMPACT_WITH_LAMMPS:-0}" = 1 ]; then pkgs+=(lammps); fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
