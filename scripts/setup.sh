#!/usr/bin/env bash
# Installs every Debian package that tangle's build and tests need.
# Idempotent: when everything is present it only checks (a second or two).
# Usage: scripts/setup.sh [--browser]   (--browser also installs Chromium for the viewer tests)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libfcl-dev libccd-dev liboctomap-dev
  libompl-dev
  # Debian's OMPL 1.5.2 forgets these in its dependencies:
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libboost-program-options-dev
  liburdfdom-dev liburdfdom-headers-dev libtinyxml2-dev
  libassimp-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libcpp-httplib-dev libgtest-dev libgmock-dev libbenchmark-dev
)
if [[ "${1:-}" == "--browser" ]]; then
  packages+=(chromium nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

echo "setup: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "setup: done"
