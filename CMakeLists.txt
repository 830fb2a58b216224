# SphereBench: simulation-in-the-loop test bench for multi-camera visual-inertial odometry.
cmake_minimum_required(VERSION 3.18)
project(SphereBench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SPHEREBENCH_BUILD_SIM "Build the MuJoCo/OSMesa simulator" ON)
option(SPHEREBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(SPHEREBENCH_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(SPHEREBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SPHEREBENCH_WERROR "Treat warnings as errors" OFF)
option(SPHEREBENCH_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang, with SPHEREBENCH_SANITIZE)" OFF)

include(GNUInstallDirs)

# Dependencies: Debian 12 packages only, found through find_package / pkg-config.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d ccalib features2d video)
find_package(yaml-cpp REQUIRED)
if(NOT TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp::yaml-cpp ALIAS yaml-cpp)
endif()
find_package(Threads REQUIRED)
find_package(CLI11 2.1 REQUIRED CONFIG)

# Warnings and sanitizers are carried by interface targets linked PRIVATE, never global flags; they
# belong to this build only and are not part of the installed link interface.
add_library(sb_warnings INTERFACE)
target_compile_options(sb_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${SPHEREBENCH_WERROR}>:-Werror>)
# UBSan's object-size and pointer-overflow checks are left out: an access outside its object is
# AddressSanitizer's to find (it checks every load and store against the allocation, which
# object-size can only do where the compiler knows the size), and a wrapped pointer matters only
# when it is dereferenced, where ASan stops it. On the Eigen-heavy filter files the two cost a
# quarter of the sanitized compile time (the Schur update: 42.7 s with them, 31.8 s without).
add_library(sb_sanitize INTERFACE)
if(SPHEREBENCH_SANITIZE)
  target_compile_options(sb_sanitize INTERFACE -fsanitize=address,undefined
    -fno-sanitize=object-size,pointer-overflow -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(sb_sanitize INTERFACE -fsanitize=address,undefined)
endif()

# Precompiled headers: the third-party and standard headers that nearly every file includes are
# parsed once per target instead of once per file (parsing Eigen, OpenCV's core and GoogleTest
# alone takes about 3 s per file on a 2-core CI machine; precompiled, a test file compiles 1–2 s
# faster). Only these outside headers: a source still includes everything it uses, and the
# installed headers do not depend on them.
option(SPHEREBENCH_PCH "Precompile the common third-party headers of each target" ON)
set(SB_PCH_HEADERS <algorithm> <cmath> <cstdint> <filesystem> <memory> <optional> <stdexcept>
  <string> <utility> <vector> <Eigen/Dense> <Eigen/Geometry> <opencv2/core.hpp>)
# sb_precompile(target [extra headers...]): the common headers, and any others, precompiled for
# one target.
function(sb_precompile target)
  if(SPHEREBENCH_PCH)
    target_precompile_headers(${target} PRIVATE ${SB_PCH_HEADERS} ${ARGN})
  endif()
endfunction()

# One library of the layered architecture: target sb_<layer>, alias sb::<layer>, installed and
# exported as SphereBench::<layer>. Its headers live under <this folder>/spherebench/<layer>/ and
# are included as "spherebench/<layer>/...", in the source tree and once installed alike.
function(sb_add_library layer)
  add_library(sb_${layer} STATIC ${ARGN})
  add_library(sb::${layer} ALIAS sb_${layer})
  set_target_properties(sb_${layer} PROPERTIES EXPORT_NAME ${layer} OUTPUT_NAME spherebench_${layer}
    POSITION_INDEPENDENT_CODE ON)
  target_include_directories(sb_${layer} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(sb_${layer} PRIVATE $<BUILD_INTERFACE:sb_warnings>
    PUBLIC $<BUILD_INTERFACE:sb_sanitize>)
  sb_precompile(sb_${layer})
  set_property(GLOBAL APPEND PROPERTY SB_LAYERS ${layer})
  set_property(GLOBAL PROPERTY SB_LAYER_DIR_${layer} ${CMAKE_CURRENT_SOURCE_DIR}/spherebench/${layer})
endfunction()

# Data the programs read (rig presets, MuJoCo scenes, scenarios): installed under
# share/spherebench/, and found at run time relative to the program (<bin>/../share/spherebench).
# The build tree mirrors that layout with links back to the sources, so no path is compiled in.
set(SPHEREBENCH_DATA_SUBDIR ${CMAKE_INSTALL_DATADIR}/spherebench)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/${SPHEREBENCH_DATA_SUBDIR})
foreach(data_dir rigs models scenarios)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${data_dir}
    ${PROJECT_BINARY_DIR}/${SPHEREBENCH_DATA_SUBDIR}/${data_dir} SYMBOLIC)
endforeach()
# Tests and benchmarks are not installed; they read the sources' data and ../shared directly.
set(SPHEREBENCH_RIGS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/rigs")
set(SPHEREBENCH_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared")

add_subdirectory(estimator)
add_subdirectory(sim)
add_subdirectory(tools)
if(SPHEREBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SPHEREBENCH_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()

include(tools/cmake/SphereBenchLayers.cmake)
sb_check_layers()
include(tools/cmake/SphereBenchInstall.cmake)
