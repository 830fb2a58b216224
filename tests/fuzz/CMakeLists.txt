# libFuzzer targets, one per reader of user files (configured with -DSPHEREBENCH_BUILD_FUZZERS=ON;
# tools/run_fuzz.sh configures, builds and runs them). Each target feeds the input to the library's
# own public reader, in memory where the library has a parse_* function taking text, else through
# a scratch file (fuzz_support.h).
#
# Needs clang (libFuzzer is clang's) and SPHEREBENCH_SANITIZE=ON: the libraries and targets are
# then built with -fsanitize=address,undefined by the project's sb_sanitize interface target. This
# file adds -fsanitize=fuzzer-no-link (coverage instrumentation for libFuzzer) to every library, so
# that the libFuzzer targets see the branches of the readers they run, but not to the test programs
# sharing the tree, which do not use it (it costs a fifth of a sanitized compile); the targets
# themselves compile and link with -fsanitize=fuzzer (instrumentation and libFuzzer's main).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "SPHEREBENCH_BUILD_FUZZERS needs clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}; "
    "configure with -DCMAKE_CXX_COMPILER=clang++ (tools/run_fuzz.sh does)")
endif()
if(NOT SPHEREBENCH_SANITIZE)
  message(FATAL_ERROR "SPHEREBENCH_BUILD_FUZZERS needs -DSPHEREBENCH_SANITIZE=ON (the fuzzers run under "
    "AddressSanitizer and UndefinedBehaviorSanitizer)")
endif()
get_property(sb_fuzz_layers GLOBAL PROPERTY SB_LAYERS)
foreach(layer IN LISTS sb_fuzz_layers)
  target_compile_options(sb_${layer} PRIVATE -fsanitize=fuzzer-no-link)
endforeach()

# Targets that reach the simulator's libraries (scenario and study readers) need SPHEREBENCH_BUILD_SIM.
set(sb_fuzz_targets "")
function(sb_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(fuzz_${name} PRIVATE
    SPHEREBENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SPHEREBENCH_SHARED_DIR="${SPHEREBENCH_SHARED_DIR}")
  target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_LIBS} sb_warnings sb_sanitize)
  set(sb_fuzz_targets ${sb_fuzz_targets} fuzz_${name} PARENT_SCOPE)
endfunction()

sb_add_fuzzer(kalibr_camchain LIBS sb::core)
sb_add_fuzzer(kalibr_imu LIBS sb::core)
sb_add_fuzzer(euroc_camera_yaml LIBS sb::core)
sb_add_fuzzer(euroc_imu_yaml LIBS sb::core)
sb_add_fuzzer(euroc_image_list LIBS sb::core)
sb_add_fuzzer(imu_csv LIBS sb::core)
sb_add_fuzzer(ground_truth_csv LIBS sb::core)
sb_add_fuzzer(tracks_csv LIBS sb::core)
sb_add_fuzzer(landmarks_csv LIBS sb::core)
sb_add_fuzzer(pfm LIBS sb::core)
sb_add_fuzzer(trajectory LIBS sb::eval)
sb_add_fuzzer(pose_covariance LIBS sb::eval)
sb_add_fuzzer(estimator_config LIBS sb::vio)
if(SPHEREBENCH_BUILD_SIM)
  sb_add_fuzzer(scenario LIBS sb::sim)
  sb_add_fuzzer(study LIBS sb::study)
endif()

# `cmake --build <dir> --target sb_fuzzers` builds every target and nothing else.
add_custom_target(sb_fuzzers DEPENDS ${sb_fuzz_targets})
