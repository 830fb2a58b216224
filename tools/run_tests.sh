#!/usr/bin/env bash
# The whole test suite (what CI runs: .ci/run calls this with no option), in two stages:
#
#   Release     build/ (clang, -O3 -DNDEBUG): the spherebench program, the benchmarks and the test
#               programs labelled cli, sim, statistical and build; runs those labels.
#   hardening   build-sanitize/ (clang, AddressSanitizer + UndefinedBehaviorSanitizer, -O1, Eigen's
#               and the code's assertions on): the test programs labelled unit and io and the
#               libFuzzer targets; runs those labels under the sanitizers (any report fails its
#               test), then the fuzz smoke (tools/run_fuzz.sh --smoke: every reader's target for a
#               few seconds).
#
# Each test runs once: the unit-level suites (unit, io) under the sanitizers, where every memory
# error, undefined behaviour or failed assertion they reach is caught; the rendering, command-line
# and statistical suites, whose minutes of rendering and filtering the sanitizers would multiply, in
# the Release build they test. Installs what is missing first, shows the output of any failing test
# and prints each stage's build and test times. Tests that need ../shared/ skip with a message when
# it is absent.
set -euo pipefail

sb_usage() {
  cat <<'EOF'
usage: bash tools/run_tests.sh [--release | --sanitize | --help]

  (no option)  both stages, Release first (what CI runs)
  --release    only the Release stage: build/ with the programs of the labels cli, sim,
               statistical and build (and the spherebench program and benchmarks); runs them
  --sanitize   only the hardening stage: build-sanitize/ (clang ASan + UBSan, -O1, assertions on)
               with the programs of the labels unit and io and the fuzz targets; runs those labels,
               then the fuzz smoke
  --help       this text

Environment: SB_BUILD_DIR (default build/), SB_SANITIZE_BUILD_DIR (default build-sanitize/), SB_JOBS
(default: the number of cores), SB_FUZZ_SMOKE_SECONDS (seconds per fuzz target, default 5; 0 skips
the smoke). The Release tree defines only its labels' tests (CMake SPHEREBENCH_TEST_LABELS); for
every test in one Release tree: cmake -S . -B build -DSPHEREBENCH_TEST_LABELS="unit;io;cli;sim;statistical;build".
EOF
}

# The Release stage. Labels: cli (runs the spherebench program), sim (renders with MuJoCo + OSMesa),
# statistical (Monte Carlo over many seeded filter runs), build (install, configure and include
# checks).
sb_release_stage() {
  local jobs="${SB_JOBS:-$(nproc 2>/dev/null || echo 2)}"
  local t0 t1 t2 rc=0
  t0=$(date +%s)
  sb_build -DSPHEREBENCH_TEST_LABELS="cli;sim;statistical;build"
  t1=$(date +%s)
  echo "[release] running the cli, sim, statistical and build tests ($jobs jobs)"
  (cd "$SB_BUILD" && ctest --output-on-failure -j "$jobs" --timeout 600) || rc=$?
  t2=$(date +%s)
  echo "[release] configure + build $((t1 - t0)) s, tests $((t2 - t1)) s"
  return $rc
}

# The hardening stage. Any report is fatal: ASan stops at the first error (halt_on_error), UBSan is
# built without recovery and prints where (print_stacktrace); leaks are checked at exit (each test's
# LSAN_OPTIONS, set by tests/CMakeLists.txt, carries the Mesa suppression of tests/lsan.supp).
# Use-after-return and initialisation-order checks are cheap enough for these suites.
sb_sanitize_stage() {
  local build="${SB_SANITIZE_BUILD_DIR:-$SB_ROOT/build-sanitize}"
  local jobs="${SB_JOBS:-$(nproc 2>/dev/null || echo 2)}"
  local smoke="${SB_FUZZ_SMOKE_SECONDS:-5}"
  local t0 t1 t2 t3 rc=0
  t0=$(date +%s)
  sb_configure_sanitize "$build" -DSPHEREBENCH_TEST_LABELS="unit;io" -DSPHEREBENCH_TEST_PROCESSES=program
  echo "[sanitize] building the unit and io test programs and the fuzz targets ($jobs jobs)"
  # Explicit: `set -e` does not act inside a function called as `stage || status=1`.
  cmake --build "$build" -j "$jobs" --target sb_tests sb_fuzzers || { echo "[sanitize] the build failed" >&2; exit 1; }
  t1=$(date +%s)
  export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:${ASAN_OPTIONS:-}"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
  echo "[sanitize] running the unit and io tests under ASan + UBSan ($jobs jobs)"
  (cd "$build" && ctest --output-on-failure -j "$jobs" --timeout 1200) || rc=$?
  t2=$(date +%s)
  if [ "$smoke" -gt 0 ]; then
    bash "$SB_ROOT/tools/run_fuzz.sh" --seconds "$smoke" --parallel "$jobs" --build "$build" --no-build \
      --no-install --out "$build/fuzz_smoke" || rc=1
  fi
  t3=$(date +%s)
  echo "[sanitize] configure + build $((t1 - t0)) s, tests $((t2 - t1)) s, fuzz smoke $((t3 - t2)) s"
  return $rc
}

stages=(release sanitize)
case "${1:-}" in
  "") ;;
  --release) stages=(release) ;;
  --sanitize) stages=(sanitize) ;;
  --help|-h) sb_usage; exit 0 ;;
  *) sb_usage >&2; exit 2 ;;
esac

source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
start=$(date +%s)
packages=()
if [[ " ${stages[*]} " == *" sanitize "* ]]; then packages=("${SB_SANITIZE_PACKAGES[@]}"); fi
sb_install_packages "${packages[@]}"
status=0
for stage in "${stages[@]}"; do
  if [ "$stage" = release ]; then sb_release_stage || status=1; fi
  if [ "$stage" = sanitize ]; then sb_sanitize_stage || status=1; fi
done
echo "[tests] ${stages[*]}: $([ $status -eq 0 ] && echo passed || echo FAILED), $(( $(date +%s) - start )) s in all"
exit $status
