#!/usr/bin/env bash
# Shared by tools/run_demo.sh, tools/run_tests.sh and tools/run_fuzz.sh: installs the Debian 12
# packages SphereBench needs (only the missing ones; apt-get as root or through sudo), configures
# and builds the Release tree in build/ (everything, or only the targets named in SB_TARGETS), and
# configures the hardening tree build-sanitize/ (clang, sanitizers, libFuzzer). Source it; it
# defines sb_setup, sb_install_packages, sb_build and sb_configure_sanitize.
set -euo pipefail

SB_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SB_BUILD="${SB_BUILD_DIR:-$SB_ROOT/build}"
SB_PACKAGES=(
  build-essential clang cmake ninja-build pkg-config
  libeigen3-dev libopencv-dev libopencv-contrib-dev libyaml-cpp-dev libcli11-dev
  libmujoco-dev libqhull-dev libosmesa6-dev zlib1g-dev
  libgtest-dev libbenchmark-dev
  slurm-wlm munge
)
# Both trees are built with clang (see sb_compiler_for); the hardening tree's sanitizer and
# libFuzzer runtimes are libclang-rt-14-dev / libfuzzer-14-dev, passed to sb_install_packages by
# tools/run_tests.sh and tools/run_fuzz.sh, not by the main job.
# shellcheck disable=SC2034  # read by the scripts that source this file
SB_SANITIZE_PACKAGES=(clang libclang-rt-14-dev libfuzzer-14-dev)

# Installs the missing ones of SB_PACKAGES and of any packages named as arguments.
# shellcheck disable=SC2120  # the arguments come from the scripts that source this file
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

# Ninja for a new build folder when it is installed (a configured folder keeps its generator): the
# Makefile generator builds several named targets one after the other (its top level is
# .NOTPARALLEL), which leaves a core idle while the single-source test programs compile.
sb_generator_for() {
  if [ ! -f "$1/CMakeCache.txt" ] && command -v ninja >/dev/null; then echo "-GNinja"; fi
}

# clang++ for a new build folder when it is installed (a configured folder keeps its compiler):
# this code's Eigen-heavy files compile in 40 % of g++ 12's time with clang 14 at -O3 (the filter's
# Schur update 17 s against 41 s, its dynamic initialisation 19 s against 36 s), which halves the
# build. g++ builds the same tree (cmake without this script uses the system's default compiler).
sb_compiler_for() {
  if [ ! -f "$1/CMakeCache.txt" ] && command -v clang++ >/dev/null; then echo "-DCMAKE_CXX_COMPILER=clang++"; fi
}

sb_build() {
  local jobs generator compiler
  jobs="$(nproc 2>/dev/null || echo 2)"
  generator="$(sb_generator_for "$SB_BUILD")"
  compiler="$(sb_compiler_for "$SB_BUILD")"
  echo "[setup] configuring and building in $SB_BUILD ($jobs jobs)"
  mkdir -p "$SB_BUILD"
  cmake -S "$SB_ROOT" -B "$SB_BUILD" ${generator:+"$generator"} ${compiler:+"$compiler"} -DCMAKE_BUILD_TYPE=Release "$@" \
    >"$SB_BUILD/configure.log" 2>&1 || { cat "$SB_BUILD/configure.log" >&2; exit 1; }
  if [ -n "${SB_TARGETS:-}" ]; then
    # shellcheck disable=SC2086  # SB_TARGETS is a list of target names
    cmake --build "$SB_BUILD" -j "$jobs" --target $SB_TARGETS || { echo "[setup] the build failed" >&2; exit 1; }
  else
    cmake --build "$SB_BUILD" -j "$jobs" || { echo "[setup] the build failed" >&2; exit 1; }
  fi
}

sb_setup() {
  sb_install_packages
  sb_build "$@"
}

# The hardening tree, one for the sanitizer suites and the fuzz targets: clang++ with
# SPHEREBENCH_SANITIZE=ON (-fsanitize=address,undefined on every library, test and fuzz target;
# UBSan without object-size and pointer-overflow, see CMakeLists.txt) and
# SPHEREBENCH_BUILD_FUZZERS=ON (which adds libFuzzer's coverage instrumentation to the libraries,
# so the fuzz targets see the readers' branches; the test programs, not instrumented themselves,
# run the libraries' instrumentation unused).
# Flags: RelWithDebInfo with its flags replaced by "-O1 -gline-tables-only": no -DNDEBUG, so
# Eigen's bounds and size assertions and the code's own assert()s are live; -O1 is ASan's
# recommended level (several times faster than -O0, exact enough stack traces); line tables give
# each report its file and line at a fraction of full -g's compile time. No benchmarks.
# Configures the folder $1 (empty: SB_SANITIZE_BUILD_DIR or build-sanitize/), passing the further
# arguments to CMake.
sb_configure_sanitize() {
  local build="${1:-${SB_SANITIZE_BUILD_DIR:-$SB_ROOT/build-sanitize}}" generator
  shift || true
  generator="$(sb_generator_for "$build")"
  mkdir -p "$build"
  echo "[setup] configuring $build (clang, ASan + UBSan + libFuzzer coverage, -O1 -gline-tables-only, no NDEBUG)"
  cmake -S "$SB_ROOT" -B "$build" ${generator:+"$generator"} -DCMAKE_CXX_COMPILER=clang++ \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -gline-tables-only" \
    -DSPHEREBENCH_SANITIZE=ON -DSPHEREBENCH_BUILD_FUZZERS=ON -DSPHEREBENCH_BUILD_BENCHMARKS=OFF "$@" \
    >"$build/configure.log" 2>&1 || { cat "$build/configure.log" >&2; exit 1; }
}
