# A downstream project, built by the `install_consumer` test against a staged install of
# SphereBench: it finds the package and links SphereBench::vio, as a user's estimator would.
cmake_minimum_required(VERSION 3.18)
project(SphereBenchConsumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(SphereBench 0.1 REQUIRED)
add_executable(consumer consumer.cpp)
target_compile_definitions(consumer PRIVATE SPHEREBENCH_DATA_DIR_INSTALLED="${SphereBench_DATA_DIR}")
target_link_libraries(consumer PRIVATE SphereBench::vio)
