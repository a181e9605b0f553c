#!/usr/bin/env bash
# Installs the Debian packages dronesim needs (only those missing), then configures and builds
# into build/. Safe to run again. Usage: tools/setup.sh   (as root on Debian 12)
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(
  g++ cmake ninja-build pkg-config
  libbullet-dev libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libbenchmark-dev
  libepoxy-dev libegl-dev libgl1-mesa-dri libassimp-dev libpng-dev
  libimgui-dev libstb-dev libglfw3-dev libx11-dev
  xvfb xauth xdotool
  liburdfdom-dev libtinyxml-dev libconsole-bridge-dev
  python3 python3-dev python3-numpy python3-pytest pybind11-dev parallel gnuplot-nox
)
tools/install_packages.sh "${packages[@]}"

# Debian's interpreter (the one python3-* packages serve), not one earlier on PATH.
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DDRONESIM_WERROR=ON \
  -DPython3_EXECUTABLE=/usr/bin/python3 -DDRONESIM_REQUIRE_PYTEST=ON -DDRONESIM_REQUIRE_PYTHON=ON >/dev/null
cmake --build build -j "$(nproc)"
