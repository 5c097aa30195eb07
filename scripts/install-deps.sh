#!/usr/bin/env bash
# Installs what contactcal needs on Debian 12 (run as root). Debian package names only.
set -euo pipefail
packages=(cmake g++ make libceres-dev libeigen3-dev libgsl-dev libfccp-dev libgtest-dev
          libbenchmark-dev libcli11-dev nlohmann-json3-dev gnuplot-nox lammps liggghts openmpi-bin)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
