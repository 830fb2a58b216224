# The `install_consumer` test (cmake -P): stages `cmake --install` of the build tree into a fresh
# folder, configures and builds tests/consumer/ against it with find_package(SphereBench), runs the
# consumer, and runs the installed spherebench program to check that it finds its data relative to
# the install prefix. Arguments: SB_BUILD_DIR, SB_CONSUMER_DIR, SB_WORK_DIR.
cmake_minimum_required(VERSION 3.18)
file(REMOVE_RECURSE "${SB_WORK_DIR}")
file(MAKE_DIRECTORY "${SB_WORK_DIR}")
set(prefix "${SB_WORK_DIR}/stage")

function(run what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${what} failed (${rc}):\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

run("cmake --install" ${CMAKE_COMMAND} --install "${SB_BUILD_DIR}" --prefix "${prefix}")
foreach(f include/spherebench/core/common/types.h include/spherebench/vio/eskf/eskf.h
          lib/cmake/SphereBench/SphereBenchConfig.cmake bin/spherebench
          share/spherebench/rigs/seeker_omni4/camchain-imucam.yaml share/spherebench/models/room.xml
          share/spherebench/scenarios/seeker_omni4_room.yaml)
  if(NOT EXISTS "${prefix}/${f}")
    message(FATAL_ERROR "the install lacks ${f}")
  endif()
endforeach()
if(EXISTS "${prefix}/include/common/types.h" OR EXISTS "${prefix}/include/types.h")
  message(FATAL_ERROR "the install puts headers on the global include path without the project prefix")
endif()

run("configuring the consumer" ${CMAKE_COMMAND} -S "${SB_CONSUMER_DIR}" -B "${SB_WORK_DIR}/consumer"
    -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release)
run("building the consumer" ${CMAKE_COMMAND} --build "${SB_WORK_DIR}/consumer")
run("running the consumer" "${SB_WORK_DIR}/consumer/consumer")
message(STATUS "${last_output}")
if(NOT last_output MATCHES "triangulation ok")
  message(FATAL_ERROR "the consumer printed: ${last_output}")
endif()

# The installed program finds share/spherebench beside its bin/, not in the source or build tree.
run("installed spherebench camera list" "${prefix}/bin/spherebench" camera list)
if(NOT last_output MATCHES "seeker_omni4  ${prefix}/share/spherebench/rigs/seeker_omni4")
  message(FATAL_ERROR "the installed program reads its rigs from elsewhere:\n${last_output}")
endif()
message(STATUS "install_consumer: the consumer built and ran against ${prefix}")
