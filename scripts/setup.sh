#!/usr/bin/env bash
# Installs the Debian 12 packages the stack needs (only the missing ones), non-interactively.
set -euo pipefail
PKGS=(
  build-essential cmake ninja-build pkg-config python3 iproute2 util-linux
  liblcm-dev liblcm-bin libglib2.0-dev
  libeigen3-dev libceres-dev libapriltag-dev libyaml-dev libjpeg62-turbo-dev libcivetweb-dev
  zlib1g-dev
  libopencv-core-dev libopencv-imgproc-dev libopencv-calib3d-dev libopencv-imgcodecs-dev
  libopencv-videoio-dev
  libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libtomlplusplus-dev
  libspdlog-dev libfmt-dev nlohmann-json3-dev
  gcc-arm-none-eabi libnewlib-arm-none-eabi libstdc++-arm-none-eabi-newlib
  clang-14 libclang-rt-14-dev
  strace
  chromium chromium-driver python3-selenium python3-pip
  liblcm-java default-jdk-headless libjchart2d-java xvfb xauth
)
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# The Python `lcm` module (Debian has none) from PyPI, into build/python-lcm for the tests and the
# examples (docs/viewer.md); not fatal: without it the Python test says so and is skipped.
python_lcm() {
  local dir="$ROOT/build/python-lcm"
  [[ -f "$dir/lcm/__init__.py" ]] && return 0
  /usr/bin/python3 -m pip install -q --disable-pip-version-check --target "$dir" "lcm>=1.5,<1.6" \
    || echo "setup: warning: could not install the Python lcm module from PyPI into $dir" >&2
}
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "setup: all ${#PKGS[@]} Debian packages present"
  python_lcm
  exit 0
fi
echo "setup: installing ${#missing[@]} missing packages: ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "setup: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
  SUDO=sudo
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
python_lcm
