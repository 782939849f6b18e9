#!/usr/bin/env bash
# Installs the Debian 12 packages settler builds and tests with (run as root). Skips apt when
# everything is already there, so repeated runs and offline machines with the packages work.
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config
  libhwy-dev libfmt-dev libcli11-dev nlohmann-json3-dev libeigen3-dev
  libhdf5-dev hdf5-tools libsqlite3-dev libmicrohttpd-dev libxxhash-dev libcpp-httplib-dev libgtest-dev
  clang-14 libfuzzer-14-dev curl python3-h5py python3-pandas python3-matplotlib
  python3-venv python3-pip python3-setuptools python3-nbclient python3-nbformat python3-ipykernel
  chromium nodejs wrk poppler-utils
  slurmctld slurmd slurm-client munge
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "installing: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
