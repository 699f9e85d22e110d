#!/usr/bin/env bash
# Install the Debian packages cpwalk needs to build, test and plot. Idempotent: when every
# package is already installed it makes no apt call at all. Everything comes from Debian's
# archive; nothing else is downloaded.
#
# To add a dependency, add its Debian package name to PACKAGES below (one array, one place).
set -euo pipefail

PACKAGES=(
  # build
  cmake g++ make pkg-config
  libeigen3-dev libyaml-cpp-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang-format
  # tests, plots and the test-side oracle
  python3-numpy python3-matplotlib python3-cvxopt libalglib-dev
  # Python bindings (built against /usr/bin/python3) and their tests
  pybind11-dev python3-dev python3-pytest
  # sweeps on a cluster (python/cpwalk/sweep.py, docs/sweep.md) and their LocalCluster test
  python3-distributed python3-dask
  # the API reference (docs/api.md) and its warning-free test api_docs
  doxygen
  # hostile input (docs/robustness.md): libFuzzer and the sanitizer runtimes for clang, and
  # llvm-symbolizer for readable sanitizer stack traces (GCC's ASan/UBSan come with g++)
  clang libclang-rt-14-dev llvm-14
  # the full robot: MuJoCo 2.2.2 (its CMake target needs qhull's headers), headless rendering
  # (EGL on Mesa's llvmpipe) and video encoding
  libmujoco-dev libqhull-dev libegl-dev libopengl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri ffmpeg
  # `cpwalk robot import` (docs/porting.md): edits the MJCF with tinyxml2
  libtinyxml2-dev
  # `cpwalk serve` (docs/serve.md): Boost.Beast for HTTP + WebSocket, nlohmann's JSON for the
  # message protocol, three.js for the page; its end-to-end test drives headless Chromium
  libboost-dev nlohmann-json3-dev libjs-three chromium chromium-driver python3-selenium
)

missing=()
for p in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [[ "$status" == installed ]] || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  echo "install_deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

if [[ $(id -u) -eq 0 ]]; then
  SUDO=()
elif command -v sudo >/dev/null 2>&1; then
  SUDO=(sudo)
else
  echo "install_deps: error: missing packages: ${missing[*]}" >&2
  echo "install_deps: error: installing them needs root, and sudo is not available." >&2
  echo "install_deps: run this script as root, or install them with apt-get yourself." >&2
  exit 1
fi

echo "install_deps: installing: ${missing[*]}"
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
"${SUDO[@]}" env DEBIAN_FRONTEND=noninteractive \
  apt-get install -y -q --no-install-recommends "${missing[@]}"
echo "install_deps: done"
