# GoogleTest suites, registered with CTest. Labels: unit (pure library), io (files), cli (runs the
# spherebench binary), sim (renders with MuJoCo + OSMesa), statistical (pure library, Monte Carlo
# over many seeded runs and long closed-loop filter runs: minutes of filtering), build (configures
# or installs the tree).
# tools/run_tests.sh runs unit and io under the sanitizers (build-sanitize/) and the other labels in
# the Release tree (build/), each tree defining only its labels' tests (SPHEREBENCH_TEST_LABELS).
#
# SPHEREBENCH_TEST_LABELS picks the labels whose tests this tree defines (default: all), so that
# each tree builds only the programs it runs.
find_package(GTest REQUIRED)
include(GoogleTest)
set(sb_all_test_labels unit io cli sim statistical build)
set(SPHEREBENCH_TEST_LABELS "${sb_all_test_labels}" CACHE STRING
  "CTest labels whose tests this tree defines (a ;-list of: ${sb_all_test_labels})")
foreach(label IN LISTS SPHEREBENCH_TEST_LABELS)
  if(NOT label IN_LIST sb_all_test_labels)
    message(FATAL_ERROR "SPHEREBENCH_TEST_LABELS: unknown label '${label}' (expected some of: ${sb_all_test_labels})")
  endif()
endforeach()
# SPHEREBENCH_TEST_PROCESSES: "test" registers every GoogleTest test as its own CTest test (one
# process each: isolated, reported and rerun one by one); "program" registers each test program as
# one CTest test running all its tests in one process. The hardening tree uses "program": there a
# process costs about 0.8 s before its first test (the sanitizer runtimes, the leak check at exit),
# which over some 800 tests was half the stage's test time. A failure still names its test in the
# program's output.
set(SPHEREBENCH_TEST_PROCESSES "test" CACHE STRING "One CTest test per GoogleTest test (test) or per test program (program)")
set_property(CACHE SPHEREBENCH_TEST_PROCESSES PROPERTY STRINGS test program)
if(NOT SPHEREBENCH_TEST_PROCESSES MATCHES "^(test|program)$")
  message(FATAL_ERROR "SPHEREBENCH_TEST_PROCESSES: expected test or program, got '${SPHEREBENCH_TEST_PROCESSES}'")
endif()
# What every test program is compiled with: its include folder, the paths it reads, GoogleTest,
# the warnings and sanitizers. One precompiled header serves them all (sb_test_pch, compiled with
# exactly these settings, as a reused precompiled header must be).
function(sb_test_settings target)
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${target} PRIVATE
    SPHEREBENCH_RIGS_DIR="${SPHEREBENCH_RIGS_DIR}"
    SPHEREBENCH_SHARED_DIR="${SPHEREBENCH_SHARED_DIR}"
    SPHEREBENCH_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    SPHEREBENCH_BIN="$<TARGET_FILE:spherebench>"
    $<$<BOOL:${SPHEREBENCH_BUILD_SIM}>:SPHEREBENCH_HAVE_SIM>)
  target_link_libraries(${target} PRIVATE sb::core GTest::gtest_main sb_warnings sb_sanitize)
endfunction()
if(SPHEREBENCH_PCH)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/sb_test_pch.cpp "// The anchor of the test programs' precompiled header.\n")
  add_library(sb_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/sb_test_pch.cpp)
  sb_test_settings(sb_test_pch)
  target_precompile_headers(sb_test_pch PRIVATE ${SB_PCH_HEADERS} <gtest/gtest.h>)
endif()
# sb_add_test(NAME LABEL label SOURCES ... [LIBS ...] [PROGRAM]): one GoogleTest program, its tests
# registered with CTest under the label (each test, or the program as one: SPHEREBENCH_TEST_PROCESSES);
# PROGRAM: its tests run the spherebench program, which is then built first.
function(sb_add_test name)
  cmake_parse_arguments(ARG "PROGRAM" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABEL IN_LIST sb_all_test_labels)
    message(FATAL_ERROR "sb_add_test(${name}): unknown LABEL '${ARG_LABEL}'")
  endif()
  if(NOT ARG_LABEL IN_LIST SPHEREBENCH_TEST_LABELS)
    return()
  endif()
  add_executable(${name} ${ARG_SOURCES})
  set_property(GLOBAL APPEND PROPERTY SB_TEST_PROGRAMS ${name})
  if(ARG_PROGRAM)
    add_dependencies(${name} spherebench)
  endif()
  sb_test_settings(${name})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  if(SPHEREBENCH_PCH)
    target_precompile_headers(${name} REUSE_FROM sb_test_pch)
  endif()
  set(env "")
  if(SPHEREBENCH_SANITIZE)
    set(env "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp")
  endif()
  if(SPHEREBENCH_TEST_PROCESSES STREQUAL "program")
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES LABELS "${ARG_LABEL}" ENVIRONMENT "${env}")
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABEL}" ENVIRONMENT "${env}"
      DISCOVERY_TIMEOUT 60)
  endif()
endfunction()
sb_add_test(camera_properties_test LABEL unit
  SOURCES camera/camera_properties_test.cpp LIBS sb::core)
sb_add_test(opencv_crosscheck_test LABEL unit
  SOURCES camera/opencv_crosscheck_test.cpp LIBS sb::core)
sb_add_test(camera_reference_test LABEL unit
  SOURCES camera/camera_reference_test.cpp LIBS sb::core)
sb_add_test(camera_equivalence_test LABEL unit
  SOURCES camera/camera_equivalence_test.cpp LIBS sb::core)
sb_add_test(rig_presets_test LABEL io
  SOURCES rig/rig_presets_test.cpp LIBS sb::core)
sb_add_test(ring_rig_test LABEL unit
  SOURCES rig/ring_rig_test.cpp LIBS sb::core)
sb_add_test(random_rig_test LABEL unit
  SOURCES rig/random_rig_test.cpp LIBS sb::core)
sb_add_test(kalibr_io_test LABEL io
  SOURCES rig/kalibr_io_test.cpp LIBS sb::core)
sb_add_test(euroc_io_test LABEL io
  SOURCES rig/euroc_io_test.cpp LIBS sb::core)
sb_add_test(rig_errors_test LABEL io
  SOURCES rig/rig_errors_test.cpp LIBS sb::core)
sb_add_test(dataset_rig_test LABEL io
  SOURCES rig/dataset_rig_test.cpp LIBS sb::core)
sb_add_test(camera_queries_test LABEL unit
  SOURCES rig/camera_queries_test.cpp LIBS sb::core)
sb_add_test(camera_validation_test LABEL unit
  SOURCES camera/camera_validation_test.cpp LIBS sb::core)
sb_add_test(cli_camera_test LABEL cli
  SOURCES tools/cli_camera_test.cpp LIBS sb::vio PROGRAM)
sb_add_test(cli_program_test LABEL cli
  SOURCES tools/cli_program_test.cpp PROGRAM)
if(SPHEREBENCH_BUILD_SIM)
  sb_add_test(osmesa_context_test LABEL sim
    SOURCES sim/osmesa_context_test.cpp LIBS sb::sim)
  sb_add_test(camera_renderer_test LABEL sim
    SOURCES sim/camera_renderer_test.cpp LIBS sb::sim)
  sb_add_test(exposure_renderer_test LABEL sim
    SOURCES sim/exposure_renderer_test.cpp LIBS sb::sim)
  sb_add_test(sensor_faults_sequence_test LABEL sim
    SOURCES sim/sensor_faults_sequence_test.cpp LIBS sb::sim PROGRAM)
  sb_add_test(alignment_truth_test LABEL sim
    SOURCES frontend/alignment_truth_test.cpp LIBS sb::sim sb::vio)
  sb_add_test(hofa_tracking_truth_test LABEL sim
    SOURCES frontend/hofa_tracking_truth_test.cpp LIBS sb::sim sb::vio PROGRAM)
  sb_add_test(hofa_seams_exposure_test LABEL sim
    SOURCES frontend/hofa_seams_exposure_test.cpp LIBS sb::sim sb::vio PROGRAM)
  sb_add_test(hofa_multi_camera_test LABEL sim
    SOURCES frontend/hofa_multi_camera_test.cpp LIBS sb::sim sb::vio PROGRAM)
  sb_add_test(matcher_hazards_test LABEL sim
    SOURCES triangulation/matcher_hazards_test.cpp LIBS sb::sim sb::vio PROGRAM)
  sb_add_test(klt_tracker_test LABEL sim
    SOURCES frontend/klt_tracker_test.cpp LIBS sb::sim sb::vio)
  sb_add_test(scenario_test LABEL io
    SOURCES sim/scenario_test.cpp LIBS sb::sim)
  sb_add_test(dataset_writer_test LABEL io
    SOURCES sim/dataset_writer_test.cpp LIBS sb::sim)
  sb_add_test(mj_scene_test LABEL sim
    SOURCES sim/mj_scene_test.cpp LIBS sb::sim)
  sb_add_test(png_encoder_test LABEL io
    SOURCES sim/png_encoder_test.cpp LIBS sb::sim)
  sb_add_test(face_plan_test LABEL unit
    SOURCES sim/face_plan_test.cpp LIBS sb::render)
  sb_add_test(slot_pipeline_test LABEL unit
    SOURCES sim/slot_pipeline_test.cpp LIBS sb::sim)
  sb_add_test(sequence_generator_test LABEL sim
    SOURCES sim/sequence_generator_test.cpp LIBS sb::sim)
  sb_add_test(clearance_test LABEL sim
    SOURCES sim/clearance_test.cpp LIBS sb::sim PROGRAM)
endif()
sb_add_test(uspm_test LABEL unit
  SOURCES panorama/uspm_test.cpp LIBS sb::vio)
sb_add_test(rigid_test LABEL unit
  SOURCES rig/rigid_test.cpp LIBS sb::core)
sb_add_test(pano_stitcher_test LABEL unit
  SOURCES panorama/pano_stitcher_test.cpp LIBS sb::vio)
sb_add_test(inverse_depth_range_test LABEL unit
  SOURCES panorama/inverse_depth_range_test.cpp LIBS sb::vio)
sb_add_test(triangulation_test LABEL unit
  SOURCES triangulation/triangulation_test.cpp LIBS sb::vio)
sb_add_test(coverage_test LABEL unit
  SOURCES triangulation/coverage_test.cpp LIBS sb::vio)
sb_add_test(pano_features_test LABEL unit
  SOURCES frontend/pano_features_test.cpp LIBS sb::vio)
sb_add_test(patch_align_test LABEL unit
  SOURCES frontend/patch_align_test.cpp LIBS sb::vio)
sb_add_test(depth_filter_test LABEL unit
  SOURCES frontend/depth_filter_test.cpp LIBS sb::vio)
sb_add_test(essential_ransac_test LABEL unit
  SOURCES frontend/essential_ransac_test.cpp LIBS sb::vio)
sb_add_test(euroc_images_test LABEL io
  SOURCES io/euroc_images_test.cpp LIBS sb::core)
sb_add_test(estimator_config_test LABEL io
  SOURCES config/estimator_config_test.cpp LIBS sb::vio)
sb_add_test(tracking_health_test LABEL unit
  SOURCES pipeline/tracking_health_test.cpp LIBS sb::vio)
sb_add_test(cross_camera_matcher_test LABEL unit
  SOURCES triangulation/cross_camera_matcher_test.cpp LIBS sb::vio)
sb_add_test(cli_pano_test LABEL cli
  SOURCES tools/cli_pano_test.cpp LIBS sb::vio PROGRAM)
sb_add_test(euroc_csv_test LABEL io
  SOURCES io/euroc_csv_test.cpp LIBS sb::core)
sb_add_test(number_text_test LABEL unit
  SOURCES io/number_text_test.cpp LIBS sb::core)
sb_add_test(yaml_writer_test LABEL unit
  SOURCES io/yaml_writer_test.cpp LIBS sb::core)
if(SPHEREBENCH_BUILD_SIM)
  sb_add_test(cli_vio_test LABEL cli
    SOURCES tools/cli_vio_test.cpp LIBS sb::sim PROGRAM)
  sb_add_test(study_test LABEL io
    SOURCES study/study_test.cpp LIBS sb::study)
  sb_add_test(study_sequence_test LABEL sim
    SOURCES study/study_sequence_test.cpp LIBS sb::study PROGRAM)
  sb_add_test(truth_matrix_sample_test LABEL sim
    SOURCES study/truth_matrix_sample_test.cpp LIBS sb::study PROGRAM)
  sb_add_test(study_slurm_test LABEL sim
    SOURCES study/study_slurm_test.cpp LIBS sb::study PROGRAM)
  sb_add_test(cli_study_test LABEL cli
    SOURCES tools/cli_study_test.cpp LIBS sb::study PROGRAM)
  sb_add_test(vio_images_truth_test LABEL sim
    SOURCES pipeline/vio_images_truth_test.cpp LIBS sb::sim sb::vio PROGRAM)
  sb_add_test(fault_matrix_test LABEL sim
    SOURCES pipeline/fault_matrix_test.cpp LIBS sb::sim sb::vio PROGRAM)
  sb_add_test(vio_images_effects_test LABEL sim
    SOURCES pipeline/vio_images_effects_test.cpp LIBS sb::sim sb::vio PROGRAM)
  sb_add_test(track_truth_independent_test LABEL sim
    SOURCES pipeline/track_truth_independent_test.cpp LIBS sb::sim sb::vio PROGRAM)
  sb_add_test(vio_hall_test LABEL sim
    SOURCES pipeline/vio_hall_test.cpp LIBS sb::sim sb::vio PROGRAM)
  sb_add_test(vio_faults_images_test LABEL sim
    SOURCES pipeline/vio_faults_images_test.cpp LIBS sb::sim sb::vio PROGRAM)
endif()
# Exact motion and the filter: sb::vio and sb::motion only, never the renderer (checked at configure
# time through SB_RENDER_FREE_TARGETS).
sb_add_test(trajectory_test LABEL unit
  SOURCES sim/trajectory_test.cpp LIBS sb::motion)
sb_add_test(imu_synth_test LABEL unit
  SOURCES sim/imu_synth_test.cpp LIBS sb::motion)
sb_add_test(imu_propagator_test LABEL unit
  SOURCES eskf/imu_propagator_test.cpp LIBS sb::vio sb::motion)
sb_add_test(imu_gap_test LABEL unit
  SOURCES eskf/imu_gap_test.cpp LIBS sb::vio sb::motion)
sb_add_test(static_init_test LABEL unit
  SOURCES eskf/static_init_test.cpp LIBS sb::vio sb::motion)
sb_add_test(eskf_filter_test LABEL unit
  SOURCES eskf/eskf_filter_test.cpp LIBS sb::vio sb::motion)
sb_add_test(eskf_consistency_test LABEL statistical
  SOURCES eskf/eskf_consistency_test.cpp LIBS sb::vio sb::motion)
sb_add_test(eskf_closed_loop_test LABEL statistical
  SOURCES eskf/eskf_closed_loop_test.cpp LIBS sb::vio sb::motion)
sb_add_test(imu_propagator_statistics_test LABEL statistical
  SOURCES eskf/imu_propagator_statistics_test.cpp LIBS sb::vio sb::motion)
sb_add_test(zero_velocity_test LABEL unit
  SOURCES eskf/zero_velocity_test.cpp LIBS sb::vio sb::motion)
sb_add_test(dynamic_init_test LABEL unit
  SOURCES eskf/dynamic_init_test.cpp LIBS sb::vio sb::motion)
sb_add_test(schur_update_test LABEL unit
  SOURCES eskf/schur_update_test.cpp LIBS sb::vio sb::motion)
sb_add_test(bearing_measurement_test LABEL unit
  SOURCES eskf/bearing_measurement_test.cpp LIBS sb::vio sb::motion)
set_property(GLOBAL APPEND PROPERTY SB_RENDER_FREE_TARGETS trajectory_test imu_synth_test
  imu_propagator_test imu_propagator_statistics_test imu_gap_test static_init_test eskf_filter_test
  eskf_closed_loop_test eskf_consistency_test zero_velocity_test dynamic_init_test schur_update_test
  bearing_measurement_test)
sb_add_test(eval_alignment_test LABEL unit
  SOURCES eval/alignment_test.cpp LIBS sb::eval)
sb_add_test(eval_metrics_test LABEL unit
  SOURCES eval/metrics_test.cpp LIBS sb::eval)
sb_add_test(eval_chi2_test LABEL unit
  SOURCES eval/chi2_test.cpp LIBS sb::eval)
sb_add_test(eval_trajectory_io_test LABEL io
  SOURCES eval/trajectory_io_test.cpp LIBS sb::eval)
sb_add_test(eval_plot_test LABEL unit
  SOURCES eval/plot_test.cpp LIBS sb::eval)
sb_add_test(cli_eval_test LABEL cli
  SOURCES eval/cli_eval_test.cpp LIBS sb::eval PROGRAM)
sb_add_test(cli_track_test LABEL cli
  SOURCES tools/cli_track_test.cpp LIBS sb::core PROGRAM)

# `cmake --build <dir> --target sb_tests` builds this tree's test programs and what they need.
get_property(sb_test_programs GLOBAL PROPERTY SB_TEST_PROGRAMS)
add_custom_target(sb_tests DEPENDS ${sb_test_programs})

if(NOT build IN_LIST SPHEREBENCH_TEST_LABELS)
  return()
endif()
# A downstream project builds and runs against a staged `cmake --install` of this tree.
add_test(NAME install_consumer COMMAND ${CMAKE_COMMAND}
  -DSB_BUILD_DIR=${PROJECT_BINARY_DIR} -DSB_CONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
  -DSB_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_consumer
  -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run_consumer_test.cmake)
set_tests_properties(install_consumer PROPERTIES LABELS build TIMEOUT 300)

# The tree configures without the simulator (SPHEREBENCH_BUILD_SIM=OFF) and defines no target
# that needs MuJoCo/OSMesa.
add_test(NAME nosim_configure COMMAND ${CMAKE_COMMAND}
  -DSB_SOURCE_DIR=${PROJECT_SOURCE_DIR} -DSB_WORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/nosim_configure
  -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake_checks/nosim_configure.cmake)
set_tests_properties(nosim_configure PROPERTIES LABELS build TIMEOUT 120)
