#!/usr/bin/env bash
# Shared by tools/run_demo.sh and tools/run_tests.sh: installs the Debian 12 packages SphereBench
# needs (only the missing ones; apt-get as root or through sudo), then configures and builds the
# Release tree in build/ (everything, or only the targets named in SB_TARGETS). Source it; it
# defines sb_setup.
set -euo pipefail

SB_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SB_BUILD="${SB_BUILD_DIR:-$SB_ROOT/build}"
SB_PACKAGES=(
  build-essential cmake pkg-config
  libeigen3-dev libopencv-dev libopencv-contrib-dev libyaml-cpp-dev libcli11-dev
  libmujoco-dev libqhull-dev libosmesa6-dev zlib1g-dev
  libgtest-dev libbenchmark-dev
  slurm-wlm munge
)
# Only for tools/run_fuzz.sh (the libFuzzer targets of tests/fuzz/ are built with clang, whose
# libFuzzer runtime is libfuzzer-14-dev / libclang-rt-14-dev); passed to sb_install_packages by
# that script, never installed by the default paths.
# shellcheck disable=SC2034  # read by tools/run_fuzz.sh, which sources this file
SB_FUZZ_PACKAGES=(clang libclang-rt-14-dev libfuzzer-14-dev)

# Installs the missing ones of SB_PACKAGES and of any packages named as arguments.
# shellcheck disable=SC2120  # the arguments come from tools/run_fuzz.sh
sb_install_packages() {
  local wanted=("${SB_PACKAGES[@]}" "$@")
  local missing=()
  for p in "${wanted[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
  done
  if [ ${#missing[@]} -eq 0 ]; then
    echo "[setup] all ${#wanted[@]} Debian packages present"
    return
  fi
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "[setup] need root or sudo to install: ${missing[*]}" >&2; exit 1; }
    sudo="sudo"
  fi
  echo "[setup] installing: ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

sb_build() {
  local jobs
  jobs="$(nproc 2>/dev/null || echo 2)"
  echo "[setup] configuring and building in $SB_BUILD ($jobs jobs)"
  mkdir -p "$SB_BUILD"
  cmake -S "$SB_ROOT" -B "$SB_BUILD" -DCMAKE_BUILD_TYPE=Release "$@" >"$SB_BUILD/configure.log" 2>&1 \
    || { cat "$SB_BUILD/configure.log" >&2; exit 1; }
  if [ -n "${SB_TARGETS:-}" ]; then
    # shellcheck disable=SC2086  # SB_TARGETS is a list of target names
    cmake --build "$SB_BUILD" -j "$jobs" --target $SB_TARGETS
  else
    cmake --build "$SB_BUILD" -j "$jobs"
  fi
}

sb_setup() {
  sb_install_packages
  sb_build "$@"
}
