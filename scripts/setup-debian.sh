#!/usr/bin/env bash
# Installs everything spacedyn needs on a fresh Debian 12 (bookworm) machine.
# Idempotent: safe to run again; apt-get skips packages that are already installed.
# Run as root, or as a user with sudo. Downloads nothing but Debian packages.
set -euo pipefail
export DEBIAN_FRONTEND=noninteractive

packages=(
  build-essential   # g++, make, libc headers
  cmake
  ninja-build
  pkg-config
  libeigen3-dev       # linear algebra (the library's only public dependency)
  nlohmann-json3-dev  # JSON model and case files
  libwebsocketpp-dev  # the live view's HTTP + WebSocket server (spacedyn rt --serve), header-only,
  libasio-dev         # on standalone Asio
  libgtest-dev        # tests
  libgmock-dev
  libbenchmark-dev    # benchmarks (bench/)
  liburdfdom-dev      # URDF loading (io/)
  libtinyxml2-dev
  liborocos-kdl-dev   # oracles for tests and benchmarks: Orocos KDL with its URDF parser,
  libkdl-parser-dev
  libmujoco-dev       # and MuJoCo
  clang               # second compiler, libFuzzer
  libclang-rt-14-dev  # clang's sanitizer and fuzzer runtimes
  clang-format        # formatting check
  gnuplot-nox         # plots of the paper reproduction
  libjs-three         # three.js r111, embedded in the pages of spacedyn view (read at build time)
  chromium            # headless browser of the viewer's tests (skipped without it)
  python3-dev         # the Python module (python/): headers of Debian's python3,
  pybind11-dev        # pybind11,
  python3-numpy       # numpy
  python3-pytest      # its tests
  mypy                # and the check of its type stubs (mypy.stubtest)
)

if [ "$(id -u)" -eq 0 ]; then
  as_root=()
elif command -v sudo >/dev/null 2>&1; then
  as_root=(sudo env DEBIAN_FRONTEND=noninteractive)
else
  echo "setup-debian.sh: run as root or install sudo" >&2
  exit 1
fi

"${as_root[@]}" apt-get update
"${as_root[@]}" apt-get install -y --no-install-recommends "${packages[@]}"
