#!/usr/bin/env bash
# Install the Debian packages cloudrp needs to build and test. Idempotent; needs root
# (or sudo) on a machine that has apt. A fresh machine has compilers, CMake and
# GoogleTest; everything else comes from here.
set -euo pipefail

PACKAGES=(
  cmake g++ clang libclang-rt-14-dev pkg-config
  libeigen3-dev libnanoflann-dev libyaml-cpp-dev libcli11-dev libfmt-dev libspdlog-dev
  nlohmann-json3-dev libtbb-dev libmodbus-dev libserialport-dev libgtest-dev libgmock-dev
  libbenchmark-dev libpolyclipping-dev
  socat python3 python3-pymodbus python3-serial-asyncio mbpoll
  libcpp-httplib-dev libsqlite3-dev chromium chromium-driver python3-selenium
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi
echo "deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -eq 0 ] || SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
