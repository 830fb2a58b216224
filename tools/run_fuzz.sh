#!/usr/bin/env bash
# Builds and runs the libFuzzer targets of tests/fuzz/ (one per reader of user files) with
# AddressSanitizer + UndefinedBehaviorSanitizer, one target at a time (or --parallel N at once),
# and writes a summary.
# Run `bash tools/run_fuzz.sh --help` for the options.
#
# Build: the hardening tree that `run_tests.sh --sanitize` also uses (default build-sanitize/,
# configured by sb_configure_sanitize in setup.sh: clang++, -DSPHEREBENCH_SANITIZE=ON
# -DSPHEREBENCH_BUILD_FUZZERS=ON, "-O1 -gline-tables-only" without -DNDEBUG, so Eigen's and the
# code's assertions stay live and abort, which libFuzzer reports); only the fuzz targets are built.
#
# Corpus: each target's seeds are copied at run time from the files the repository ships (rigs/,
# scenarios/, tests/eval/data/, tests/fuzz/seeds/) and from ../shared/data when it is there (the
# EuRoC slice's sensor.yaml and data.csv files, the first lines of its big CSVs), into
# <build>/seeds/<target>/; what libFuzzer finds is kept in <build>/corpus/<target>/, which later runs
# start from. Inputs that crash, leak, trip a sanitizer, break a reader's documented promise,
# run out of memory or take longer than 10 s are saved under <out>/artifacts/<target>/ (and
# copied to --findings DIR when given).
set -euo pipefail

SB_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
SHARED="$SB_ROOT/../shared/data"
EUROC="$SHARED/euroc_v101_micro/mav0"

ALL_TARGETS=(kalibr_camchain kalibr_imu euroc_camera_yaml euroc_imu_yaml euroc_image_list imu_csv
  ground_truth_csv tracks_csv landmarks_csv pfm trajectory pose_covariance estimator_config scenario
  study)

usage() {
  cat <<EOF
usage: bash tools/run_fuzz.sh [--smoke | --seconds N] [--target NAME]... [options]

Builds the libFuzzer targets (clang, ASan + UBSan) and runs each for a fixed time, one after the
other (or N at a time), then writes <out>/summary.csv and <out>/summary.txt.

  --smoke          every target for 5 s (the CI smoke of run_tests.sh: about 75 s of fuzzing)
  --seconds N      every target for N seconds (default 60)
  --target NAME    only this target (repeatable); names: ${ALL_TARGETS[*]}
  --list           print the target names and exit
  --out DIR        report folder (default: <build>/report)
  --build DIR      build folder (default: $SB_ROOT/build-sanitize)
  --findings DIR   also copy each finding (input, log) to DIR/<target>/
  --fresh-corpus   start from the seeds only (remove <build>/corpus/<target> first)
  --keep-going     run libFuzzer in fork mode (-fork=1 -ignore_crashes=1 -ignore_timeouts=1
                   -ignore_ooms=1): it goes on after a finding and collects every one
  --no-build       use the targets already built in <build>
  --no-install     do not install missing Debian packages
  --jobs N         build jobs (default: the number of cores)
  --parallel N     targets fuzzed at the same time, one process each (default 1; the CI smoke
                   uses the number of cores)
  --help           this text

Every run uses -seed=1 (deterministic mutations), -timeout=10 (a slower input is a finding),
-rss_limit_mb=2048 and the target's dictionary (tests/fuzz/dict/). Exit status: 0 when every
target ended without a finding, 1 otherwise, 2 for a usage error.
Reproduce a finding: <build>/tests/fuzz/fuzz_<target> <artifact file>
EOF
}

seconds=60
targets=()
out=""
build="${SB_SANITIZE_BUILD_DIR:-$SB_ROOT/build-sanitize}"
findings=""
fresh=0
keep_going=0
do_build=1
do_install=1
jobs="$(nproc 2>/dev/null || echo 2)"
parallel=1
while [ $# -gt 0 ]; do
  case "$1" in
    --smoke) seconds=5 ;;
    --seconds) seconds="${2:?--seconds needs a number}"; shift ;;
    --target) targets+=("${2:?--target needs a name}"); shift ;;
    --list) printf '%s\n' "${ALL_TARGETS[@]}"; exit 0 ;;
    --out) out="${2:?--out needs a folder}"; shift ;;
    --build) build="${2:?--build needs a folder}"; shift ;;
    --findings) findings="${2:?--findings needs a folder}"; shift ;;
    --fresh-corpus) fresh=1 ;;
    --keep-going) keep_going=1 ;;
    --no-build) do_build=0 ;;
    --no-install) do_install=0 ;;
    --jobs) jobs="${2:?--jobs needs a number}"; shift ;;
    --parallel) parallel="${2:?--parallel needs a number}"; shift ;;
    --help|-h) usage; exit 0 ;;
    *) echo "run_fuzz.sh: unknown option '$1'" >&2; usage >&2; exit 2 ;;
  esac
  shift
done
if ! [[ "$parallel" =~ ^[0-9]+$ ]] || [ "$parallel" -lt 1 ]; then
  echo "run_fuzz.sh: --parallel expects a positive integer, got '$parallel'" >&2
  exit 2
fi
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || [ "$seconds" -lt 1 ]; then
  echo "run_fuzz.sh: --seconds expects a positive integer, got '$seconds'" >&2
  exit 2
fi
[ ${#targets[@]} -gt 0 ] || targets=("${ALL_TARGETS[@]}")
for t in "${targets[@]}"; do
  if [[ " ${ALL_TARGETS[*]} " != *" $t "* ]]; then
    echo "run_fuzz.sh: unknown target '$t' (known: ${ALL_TARGETS[*]})" >&2
    exit 2
  fi
done
build="$(mkdir -p "$build" && cd "$build" && pwd)"
out="${out:-$build/report}"
mkdir -p "$out"
out="$(cd "$out" && pwd)"

# --- packages and build ------------------------------------------------------------------------
# shellcheck source=setup.sh
source "$SB_ROOT/tools/setup.sh"
if [ $do_install -eq 1 ]; then sb_install_packages "${SB_SANITIZE_PACKAGES[@]}"; fi
if [ $do_build -eq 1 ]; then
  sb_configure_sanitize "$build"
  build_targets=()
  for t in "${targets[@]}"; do build_targets+=("fuzz_$t"); done
  echo "[fuzz] building ${#build_targets[@]} targets ($jobs jobs)"
  cmake --build "$build" -j "$jobs" --target "${build_targets[@]}"
fi

# --- seeds ---------------------------------------------------------------------------------------
# copy_seed FILE DIR [LINES]: FILE (or its first LINES lines) into DIR, named after its path so that
# equal basenames (sensor.yaml, data.csv) do not collide. Missing files (no ../shared) are skipped.
copy_seed() {
  local file="$1" dir="$2" lines="${3:-}"
  [ -f "$file" ] || return 0
  local rel="${file#"$SB_ROOT"/}"
  rel="${rel#../}"
  local name="${rel//\//_}"
  if [ -n "$lines" ]; then
    head -n "$lines" "$file" >"$dir/$name"
  else
    cp "$file" "$dir/$name"
  fi
}

# The shipped study files are the studies/ YAML files with a top-level rigs: list; the others
# there (room.yaml, corridor.yaml, hall.yaml) are scenario files the studies name.
study_files() { grep -l '^rigs:' "$SB_ROOT"/scenarios/studies/*.yaml 2>/dev/null || true; }
scenario_files() {
  local f
  for f in "$SB_ROOT"/scenarios/*.yaml "$SB_ROOT"/scenarios/studies/*.yaml; do
    [ "$(basename "$f")" = estimator_default.yaml ] && continue
    grep -q '^rigs:' "$f" && continue
    echo "$f"
  done
}

make_seeds() {
  local t="$1" dir="$2" f
  rm -rf "$dir"
  mkdir -p "$dir"
  if [ -d "$SB_ROOT/tests/fuzz/seeds/$t" ]; then
    cp "$SB_ROOT/tests/fuzz/seeds/$t"/* "$dir"/
  fi
  case "$t" in
    kalibr_camchain)
      for f in "$SB_ROOT"/rigs/*/camchain-imucam.yaml; do copy_seed "$f" "$dir"; done
      copy_seed "$SHARED/tumvi_room1_calib_gt/calib_openvins_tum_vi/kalibr_imucam_chain.yaml" "$dir" ;;
    kalibr_imu)
      for f in "$SB_ROOT"/rigs/*/imu.yaml; do copy_seed "$f" "$dir"; done
      copy_seed "$SHARED/tumvi_room1_calib_gt/calib_openvins_tum_vi/kalibr_imu_chain.yaml" "$dir" ;;
    euroc_camera_yaml|euroc_imu_yaml)
      for f in "$EUROC"/*/sensor.yaml "$EUROC"/body.yaml; do copy_seed "$f" "$dir"; done ;;
    euroc_image_list)
      copy_seed "$EUROC/cam0/data.csv" "$dir"
      copy_seed "$EUROC/cam1/data.csv" "$dir" ;;
    imu_csv)
      copy_seed "$EUROC/imu0/data.csv" "$dir" 200 ;;
    ground_truth_csv)
      copy_seed "$EUROC/state_groundtruth_estimate0/data.csv" "$dir" 100 ;;
    trajectory)
      for f in "$SB_ROOT"/tests/eval/data/*.txt; do copy_seed "$f" "$dir" 200; done
      copy_seed "$EUROC/state_groundtruth_estimate0/data.csv" "$dir" 100
      copy_seed "$SHARED/euroc_v101_micro/extras/V1_01_easy_original_groundtruth.tum.txt" "$dir" 100
      copy_seed "$SHARED/tumvi_room1_calib_gt/dataset-room1_512_16/mav0/mocap0/data.csv" "$dir" 100 ;;
    estimator_config)
      copy_seed "$SB_ROOT/scenarios/estimator_default.yaml" "$dir" ;;
    scenario)
      while read -r f; do copy_seed "$f" "$dir"; done < <(scenario_files) ;;
    study)
      while read -r f; do copy_seed "$f" "$dir"; done < <(study_files) ;;
    tracks_csv|landmarks_csv|pfm|pose_covariance) ;;  # hand-made seeds only (tests/fuzz/seeds/)
  esac
}

# The dictionary of a target: YAML syntax plus its own keys, or the numeric-table tokens, or PFM's.
make_dict() {
  local t="$1" file="$2" d="$SB_ROOT/tests/fuzz/dict"
  case "$t" in
    kalibr_camchain|kalibr_imu) cat "$d/yaml.dict" "$d/kalibr.dict" ;;
    euroc_camera_yaml|euroc_imu_yaml) cat "$d/yaml.dict" "$d/euroc_sensor.dict" ;;
    estimator_config) cat "$d/yaml.dict" "$d/estimator_config.dict" ;;
    scenario) cat "$d/yaml.dict" "$d/scenario.dict" "$d/kalibr.dict" ;;
    study) cat "$d/yaml.dict" "$d/study.dict" ;;
    pfm) cat "$d/pfm.dict" ;;
    *) cat "$d/csv.dict" ;;
  esac >"$file"
}

# --- one target ----------------------------------------------------------------------------------
# Fields of the last libFuzzer status line ("#N ... cov: C ft: F corp: U/B ... exec/s: E", or in
# fork mode "#N: cov: C ft: F corp: U exec/s: E ...").
status_field() {  # status_field LINE KEY
  sed -n "s|.* $2: \([0-9]*\).*|\1|p" <<<"$1"
}

csv="$out/summary.csv"
txt="$out/summary.txt"
echo "target,seconds,executions,exec_per_s,corpus_units,coverage_cov,coverage_ft,peak_rss_mb,result,artifacts" >"$csv"
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:detect_stack_use_after_return=1:check_initialization_order=1:strict_init_order=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:${UBSAN_OPTIONS:-}"
export LSAN_OPTIONS="suppressions=$SB_ROOT/tests/lsan.supp:${LSAN_OPTIONS:-}"
tmp_base=/dev/shm
[ -w "$tmp_base" ] || tmp_base="${TMPDIR:-/tmp}"
# fuzz_target NAME INDEX: one target's run; its summary row goes to <rows>/NAME.csv and the lines
# describing its findings (none: empty) to <rows>/NAME.details, so that targets can run side by side.
fuzz_target() {
  local t="$1" index="$2"
  local bin seeds corpus art log dict scratch t0 rc pid next_report now elapsed last execs rate rss cov ft
  local units result what artifacts details="" a
  local -a args found
  bin="$build/tests/fuzz/fuzz_$t"
  if [ ! -x "$bin" ]; then
    echo "[fuzz] $index/${#targets[@]} $t: not built (SPHEREBENCH_BUILD_SIM=OFF?), skipped" >&2
    echo "$t,0,,,,,,,skipped," >"$rows/$t.csv"
    return 0
  fi
  seeds="$build/seeds/$t"
  corpus="$build/corpus/$t"
  art="$out/artifacts/$t"
  log="$out/$t.log"
  dict="$build/dict/$t.dict"
  make_seeds "$t" "$seeds"
  mkdir -p "$build/dict"
  make_dict "$t" "$dict"
  [ $fresh -eq 1 ] && rm -rf "$corpus"
  mkdir -p "$corpus"
  rm -rf "$art"
  mkdir -p "$art"
  scratch="$(mktemp -d "$tmp_base/sb_fuzz_run.XXXXXX")"
  args=(-seed=1 -timeout=10 -rss_limit_mb=2048 -max_total_time="$seconds" -print_final_stats=1
    -dict="$dict" -artifact_prefix="$art/")
  [ $keep_going -eq 1 ] && args+=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  echo "[fuzz] $index/${#targets[@]} $t: ${seconds} s, $(find "$seeds" -type f | wc -l) seeds, $(find "$corpus" -type f | wc -l) corpus files"
  t0=$(date +%s)
  rc=0
  # The corpus folder comes first: libFuzzer writes the inputs it finds there, the seeds stay as
  # copied. SIGINT past the deadline makes libFuzzer print its final statistics before exiting.
  SB_FUZZ_TMPDIR="$scratch" timeout -s INT -k 30 $((seconds + 120)) \
    "$bin" "${args[@]}" "$corpus" "$seeds" >"$log" 2>&1 &
  pid=$!
  next_report=$((t0 + 60))
  while kill -0 "$pid" 2>/dev/null; do
    sleep 2
    now=$(date +%s)
    if [ "$now" -ge "$next_report" ]; then
      last="$(grep -a -E '^#[0-9]+' "$log" | tail -n 1 || true)"
      echo "[fuzz]   $t: $((now - t0)) s: ${last:-starting}"
      next_report=$((now + 60))
    fi
  done
  wait "$pid" || rc=$?
  elapsed=$(( $(date +%s) - t0 ))
  rm -rf "$scratch"

  last="$(grep -a -E '^#[0-9]+' "$log" | tail -n 1 || true)"
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)"
  [ -n "$execs" ] || execs="$(sed -n 's/^#\([0-9]*\).*/\1/p' <<<"$last")"
  rate="$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -n 1)"
  [ -n "$rate" ] || rate="$(status_field "$last" 'exec/s')"
  rss="$(sed -n 's/^stat::peak_rss_mb: *//p' "$log" | tail -n 1)"
  cov="$(status_field "$last" cov)"
  ft="$(status_field "$last" ft)"
  units="$(status_field "$last" corp)"
  mapfile -t found < <(find "$art" -type f \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' \
    -o -name 'oom-*' -o -name 'slow-unit-*' \) | sort)
  result=ok
  # Any artifact, or a non-zero exit (libFuzzer's error exit, or 124: it did not stop in time).
  if [ ${#found[@]} -gt 0 ] || [ "$rc" -ne 0 ]; then
    result=finding
    # The first report line: a sanitizer SUMMARY, a broken promise (==sb-fuzz==), an uncaught
    # exception, libFuzzer's deadly signal, timeout or out-of-memory notice.
    what="$(grep -a -m 1 -E '^SUMMARY: |==sb-fuzz==|terminate called|runtime error:|ERROR: libFuzzer|==ERROR: ' "$log" || true)"
    details+="$t: ${what:-exit status $rc}"$'\n'
    for a in "${found[@]}"; do details+="    input: $a"$'\n'; done
    details+="    log:   $log"$'\n'
    details+="    reproduce: $bin ${found[0]:-<input>}"$'\n'
    if [ -n "$findings" ]; then
      mkdir -p "$findings/$t"
      for a in "${found[@]}"; do cp "$a" "$findings/$t/"; done
      cp "$log" "$findings/$t/"
    fi
  fi
  artifacts="$(IFS=' '; echo "${found[*]:-}")"
  echo "$t,$elapsed,${execs:-},${rate:-},${units:-},${cov:-},${ft:-},${rss:-},$result,$artifacts" >"$rows/$t.csv"
  printf '%s' "$details" >"$rows/$t.details"
  echo "[fuzz] $index/${#targets[@]} $t: $result after $elapsed s: ${execs:-?} execs (${rate:-?}/s), cov ${cov:-?}, ft ${ft:-?}, corpus ${units:-?}"
}

rows="$out/rows"
rm -rf "$rows"
mkdir -p "$rows"
start_all=$(date +%s)
index=0
for t in "${targets[@]}"; do
  index=$((index + 1))
  if [ "$parallel" -le 1 ]; then
    fuzz_target "$t" "$index"
  else
    while [ "$(jobs -rp | wc -l)" -ge "$parallel" ]; do wait -n || true; done
    fuzz_target "$t" "$index" &
  fi
done
wait
# The summary in the targets' order, whatever order they finished in.
findings_total=0
details=""
for t in "${targets[@]}"; do
  cat "$rows/$t.csv" >>"$csv"
  if [ -s "$rows/$t.details" ]; then
    findings_total=$((findings_total + 1))
    details+="$(cat "$rows/$t.details")"$'\n'
  fi
done
total=$(( $(date +%s) - start_all ))

{
  echo "SphereBench fuzzing: ${#targets[@]} targets, ${seconds} s each, $total s in all ($(date -u +%Y-%m-%dT%H:%M:%SZ))"
  echo "build: $build (clang, -fsanitize=fuzzer,address,undefined, $(sed -n 's/^CMAKE_CXX_FLAGS_RELWITHDEBINFO:STRING=//p' "$build/CMakeCache.txt"))"
  echo
  if command -v column >/dev/null; then column -s, -t <"$csv" | cut -c1-160; else cat "$csv"; fi
  echo
  if [ $findings_total -eq 0 ]; then
    echo "No findings: no crash, sanitizer report, leak, broken round trip, timeout or out-of-memory."
  else
    echo "Findings in $findings_total target(s):"
    printf '%s' "$details"
  fi
} >"$txt"
echo
cat "$txt"
echo "[fuzz] summary: $csv, $txt"
[ $findings_total -eq 0 ]
