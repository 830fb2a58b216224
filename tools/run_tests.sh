#!/usr/bin/env bash
# The whole test suite. Installs what is missing, builds, then runs CTest and shows the output of
# any failing test. Tests that need ../shared/ skip with a message when it is absent.
#
# `--sanitize` runs the unit-level suites (CTest labels unit and io) under AddressSanitizer and
# UndefinedBehaviorSanitizer instead, in their own tree build-sanitize/ (see sb_sanitize_tests).
set -euo pipefail

sb_usage() {
  cat <<'EOF'
usage: bash tools/run_tests.sh [--sanitize | --help]

  (no option)  install what is missing, build the Release tree build/ (everything), run the whole
               CTest suite
  --sanitize   install what is missing, build build-sanitize/ with -DSPHEREBENCH_SANITIZE=ON
               (gcc AddressSanitizer + UndefinedBehaviorSanitizer, -O1 -g, assertions on), only the
               test programs labelled unit or io, and run those labels; any sanitizer report fails
               its test. Prints the configure+build and the test times.
  --help       this text

Environment for --sanitize: SB_SANITIZE_BUILD_DIR (default build-sanitize/), SB_JOBS (default:
the number of cores), SB_SANITIZE_LABELS (a CTest label regex, default ^(unit|io)$; labels other
than unit and io also build the spherebench program, which the cli and sim tests run).
EOF
}

# The sanitizer variant. Built with the project's compiler (gcc) and its SPHEREBENCH_SANITIZE option
# (-fsanitize=address,undefined -fno-sanitize-recover=undefined on every library and test).
# Flags: RelWithDebInfo with its flags replaced by "-O1 -g": no -DNDEBUG, so Eigen's bounds and
# size assertions and the code's own assert()s are live; -O1 (ASan's recommended level) keeps the
# stack traces exact enough to read while running the suites several times faster than -O0, and
# builds faster than -O2. Only the test programs of the chosen labels are built (the list is read
# from tests/CMakeLists.txt, whose sb_add_test calls carry NAME LABEL on one line; a program the
# list missed would show up in CTest as a *_NOT_BUILT test and fail, never be skipped silently).
sb_sanitize_tests() {
  local build="${SB_SANITIZE_BUILD_DIR:-$SB_ROOT/build-sanitize}"
  local jobs="${SB_JOBS:-$(nproc 2>/dev/null || echo 2)}"
  local labels="${SB_SANITIZE_LABELS:-^(unit|io)\$}"
  local t0 t1 t2
  t0=$(date +%s)
  sb_install_packages
  echo "[sanitize] configuring $build (gcc, ASan + UBSan, -O1 -g, no NDEBUG)"
  mkdir -p "$build"
  # Ninja when it is there and the folder is new (a configured folder keeps its generator): the
  # Makefile generator builds several named targets one after the other (its top level is
  # .NOTPARALLEL), which leaves a core idle while the single-source test programs compile.
  local generator=()
  if [ ! -f "$build/CMakeCache.txt" ] && command -v ninja >/dev/null; then generator=(-G Ninja); fi
  cmake -S "$SB_ROOT" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g" -DSPHEREBENCH_SANITIZE=ON \
    -DSPHEREBENCH_BUILD_BENCHMARKS=OFF >"$build/configure.log" 2>&1 \
    || { cat "$build/configure.log" >&2; exit 1; }
  local targets=()
  local name label
  while read -r name label; do
    if [[ "$label" =~ $labels ]]; then targets+=("$name"); fi
  done < <(sed -n 's/^[[:space:]]*sb_add_test(\([A-Za-z0-9_]*\) LABEL \([A-Za-z0-9_]*\).*/\1 \2/p' \
             "$SB_ROOT/tests/CMakeLists.txt")
  if [[ cli =~ $labels || sim =~ $labels ]]; then targets+=(spherebench); fi
  if [ ${#targets[@]} -eq 0 ]; then
    echo "[sanitize] no test program matches the labels $labels" >&2
    exit 1
  fi
  echo "[sanitize] building ${#targets[@]} targets ($jobs jobs)"
  cmake --build "$build" -j "$jobs" --target "${targets[@]}"
  t1=$(date +%s)
  # Any report is fatal: ASan stops at the first error (halt_on_error), UBSan is built without
  # recovery and prints where (print_stacktrace); leaks are checked at exit (each test's
  # LSAN_OPTIONS, set by tests/CMakeLists.txt, carries the Mesa suppression of tests/lsan.supp).
  # Use-after-return and initialisation-order checks are cheap enough for these suites.
  export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:${ASAN_OPTIONS:-}"
  export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
  # install_consumer is left out: it installs the tree and links a plain (uninstrumented) consumer
  # against the instrumented static libraries, which cannot link without -fsanitize, and it needs
  # the spherebench program; it checks packaging, not memory safety.
  cd "$build"
  local rc=0
  ctest --output-on-failure -j "$jobs" --timeout 1200 -L "$labels" -E '^install_consumer$' || rc=$?
  t2=$(date +%s)
  echo "[sanitize] configure + build $((t1 - t0)) s, tests $((t2 - t1)) s, total $((t2 - t0)) s"
  return $rc
}

case "${1:-}" in
  "") ;;
  --sanitize)
    source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
    sb_sanitize_tests
    exit $? ;;
  --help|-h) sb_usage; exit 0 ;;
  *) sb_usage >&2; exit 2 ;;
esac

source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
sb_setup
cd "$SB_BUILD"
ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" --timeout 600
