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

# Dependencies: Debian 12 packages only, found through find_package / pkg-config.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs calib3d ccalib features2d)
find_package(yaml-cpp REQUIRED)
if(NOT TARGET yaml-cpp::yaml-cpp)
  add_library(yaml-cpp::yaml-cpp ALIAS yaml-cpp)
endif()
find_package(Threads REQUIRED)

# Warnings and sanitizers are carried by an interface target linked PRIVATE, never global flags.
add_library(sb_warnings INTERFACE)
target_compile_options(sb_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${SPHEREBENCH_WERROR}>:-Werror>)
add_library(sb_sanitize INTERFACE)
if(SPHEREBENCH_SANITIZE)
  target_compile_options(sb_sanitize INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(sb_sanitize INTERFACE -fsanitize=address,undefined)
endif()

# Where the committed presets live; the CLI and tests resolve preset names against it.
set(SPHEREBENCH_RIGS_DIR "${CMAKE_CURRENT_SOURCE_DIR}/rigs")
set(SPHEREBENCH_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared")

add_subdirectory(estimator)
if(SPHEREBENCH_BUILD_SIM)
  add_subdirectory(sim)
endif()
add_subdirectory(tools)
if(SPHEREBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
