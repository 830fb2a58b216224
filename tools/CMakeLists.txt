# The spherebench command-line program (git-style subcommands) and the benchmark programs.
add_executable(spherebench
  spherebench/main.cpp
  spherebench/cmd_camera.cpp
  spherebench/cmd_pano.cpp
  spherebench/cmd_eval.cpp
  spherebench/cmd_vio.cpp
)
target_compile_definitions(spherebench PRIVATE SPHEREBENCH_RIGS_DIR="${SPHEREBENCH_RIGS_DIR}"
  SPHEREBENCH_VERSION="${PROJECT_VERSION}")
target_link_libraries(spherebench PRIVATE sb::estimator sb_warnings sb_sanitize)
if(SPHEREBENCH_BUILD_SIM)
  # The simulator subcommands; without the simulator the program still builds with the others.
  target_sources(spherebench PRIVATE spherebench/cmd_sim.cpp)
  target_compile_definitions(spherebench PRIVATE SPHEREBENCH_HAVE_SIM
    SPHEREBENCH_MODELS_DIR="${CMAKE_SOURCE_DIR}/models")
  target_link_libraries(spherebench PRIVATE sb::sim)
endif()

if(SPHEREBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_camera bench/bench_camera.cpp)
  target_link_libraries(bench_camera PRIVATE sb::estimator benchmark::benchmark sb_warnings)
  add_executable(bench_panorama bench/bench_panorama.cpp)
  target_compile_definitions(bench_panorama PRIVATE SPHEREBENCH_RIGS_DIR="${SPHEREBENCH_RIGS_DIR}")
  target_link_libraries(bench_panorama PRIVATE sb::estimator benchmark::benchmark sb_warnings)
  add_executable(bench_triangulation bench/bench_triangulation.cpp)
  target_compile_definitions(bench_triangulation PRIVATE SPHEREBENCH_RIGS_DIR="${SPHEREBENCH_RIGS_DIR}")
  # The analytic sphere scene of the tests is the benchmark's input too.
  target_include_directories(bench_triangulation PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(bench_triangulation PRIVATE sb::estimator benchmark::benchmark sb_warnings)
  if(SPHEREBENCH_BUILD_SIM)
    add_executable(bench_eskf bench/bench_eskf.cpp)
    target_compile_definitions(bench_eskf PRIVATE SPHEREBENCH_RIGS_DIR="${SPHEREBENCH_RIGS_DIR}"
      SPHEREBENCH_SHARED_DIR="${SPHEREBENCH_SHARED_DIR}")
    # The filter tests' truth-driven workload (tests/support/truth_vio.h) is the benchmark's input.
    target_include_directories(bench_eskf PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_link_libraries(bench_eskf PRIVATE sb::sim benchmark::benchmark sb_warnings)
    add_executable(bench_sim bench/bench_sim.cpp)
    target_compile_definitions(bench_sim PRIVATE SPHEREBENCH_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    target_link_libraries(bench_sim PRIVATE sb::sim sb_warnings)
  endif()
endif()
