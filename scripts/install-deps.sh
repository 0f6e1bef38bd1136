#!/usr/bin/env bash
# Installs lfgen's build and run dependencies from Debian's packages (and nothing else).
# Idempotent: when every package is already installed it returns in well under a second.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libtorch-dev libopenblas0-pthread
  libmujoco-dev libeigen3-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev libspdlog-dev
  libtbb-dev libopenmpi-dev openmpi-bin
  libcairo2-dev
  pybind11-dev python3-dev python3-numpy python3-matplotlib python3-pytest
  python3-venv python3-pip python3-setuptools python3-wheel
  python3-torch ffmpeg    # examples/ (PyTorch agents on lfgen.VectorEnv); lfgen render videos
  libgtest-dev libgmock-dev libbenchmark-dev
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
