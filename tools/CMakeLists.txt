# The spherebench command-line program (git-style subcommands) and the benchmark programs.
add_executable(spherebench
  spherebench/main.cpp
  spherebench/cmd_camera.cpp
  spherebench/cmd_pano.cpp
  spherebench/cmd_eval.cpp
  spherebench/cmd_track.cpp
  spherebench/cmd_vio.cpp
  spherebench/help_format.cpp
  spherebench/option_values.cpp
)
target_compile_definitions(spherebench PRIVATE SPHEREBENCH_VERSION="${PROJECT_VERSION}")
target_link_libraries(spherebench PRIVATE sb::vio sb::eval sb::core CLI11::CLI11 sb_warnings sb_sanitize)
sb_precompile(spherebench <CLI/CLI.hpp>)
if(SPHEREBENCH_BUILD_SIM)
  # The simulator subcommands; without the simulator the program still builds with the others.
  target_sources(spherebench PRIVATE spherebench/cmd_sim.cpp spherebench/cmd_study.cpp)
  target_compile_definitions(spherebench PRIVATE SPHEREBENCH_HAVE_SIM)
  target_link_libraries(spherebench PRIVATE sb::sim sb::study)
endif()

if(SPHEREBENCH_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  function(sb_add_benchmark name)
    cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
    add_executable(${name} bench/${name}.cpp)
    target_compile_definitions(${name} PRIVATE SPHEREBENCH_RIGS_DIR="${SPHEREBENCH_RIGS_DIR}"
      SPHEREBENCH_SHARED_DIR="${SPHEREBENCH_SHARED_DIR}" SPHEREBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    # Benchmarks reuse the tests' workloads (tests/support).
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark sb_warnings)
  endfunction()
  sb_add_benchmark(bench_camera LIBS sb::core)
  sb_add_benchmark(bench_panorama LIBS sb::vio)
  sb_add_benchmark(bench_triangulation LIBS sb::vio)
  # The filter's benchmark drives it with exact motion only: no renderer.
  sb_add_benchmark(bench_eskf LIBS sb::vio sb::motion)
  set_property(GLOBAL APPEND PROPERTY SB_RENDER_FREE_TARGETS bench_eskf)
  if(SPHEREBENCH_BUILD_SIM)
    sb_add_benchmark(bench_sim LIBS sb::sim)
    sb_add_benchmark(bench_frontend LIBS sb::sim sb::vio)
    sb_add_benchmark(bench_vio LIBS sb::sim sb::vio)
  endif()
endif()
