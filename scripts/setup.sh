#!/usr/bin/env bash
# Installs every Debian package that tangle's build and tests need, and builds the viewer
# (web/: three.js, esbuild and playwright-core from npm, pinned by web/package-lock.json).
# Idempotent: when everything is present it only checks (a second or two).
# Usage: scripts/setup.sh [--browser | --fuzz | --format]   (--browser also installs Chromium for
# the viewer tests, --fuzz clang and libFuzzer, --format clang-format for scripts/format.sh)
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libeigen3-dev libfcl-dev libccd-dev liboctomap-dev
  libompl-dev
  # Debian's OMPL 1.5.2 forgets these in its dependencies:
  libboost-serialization-dev libboost-filesystem-dev libboost-system-dev libboost-program-options-dev
  liburdfdom-dev liburdfdom-headers-dev libtinyxml2-dev liborocos-kdl-dev
  libassimp-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libcpp-httplib-dev libgtest-dev libgmock-dev libbenchmark-dev
  # The Python module (python/) and its tests and example:
  python3-dev pybind11-dev python3-pybind11 python3-numpy python3-pytest python3-matplotlib
)
case "${1:-}" in
  --browser) packages+=(chromium) ;;
  --fuzz) packages+=(clang libclang-rt-14-dev) ;;  # libFuzzer's runtime
  --format) packages+=(clang-format) ;;              # Debian 12's: version 14, what the tree is formatted with
esac
# Node.js builds the viewer. A machine may have it from elsewhere (NodeSource's nodejs
# bundles npm): only ask Debian for what is missing.
command -v node > /dev/null || packages+=(nodejs)
command -v npm > /dev/null || packages+=(npm)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
else
  echo "setup: installing ${missing[*]}"
  SUDO=""
  if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
  echo "setup: packages done"
fi

# The viewer: npm packages as locked, then the bundle when a source is newer than it.
web="$(cd "$(dirname "${BASH_SOURCE[0]}")/../web" && pwd)"
if [[ ! -f "$web/node_modules/.package-lock.json" || "$web/package-lock.json" -nt "$web/node_modules/.package-lock.json" ]]; then
  echo "setup: installing the viewer's npm packages"
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error)
fi
if [[ ! -f "$web/dist/viewer.js" ]] || [[ -n "$(find "$web/src" "$web/index.html" "$web/build.mjs" "$web/package-lock.json" -newer "$web/dist/viewer.js" 2> /dev/null)" ]]; then
  (cd "$web" && npm run --silent build)
fi
