# The `nosim_configure` test (cmake -P): configures the source tree with SPHEREBENCH_BUILD_SIM=OFF,
# as a user without MuJoCo/OSMesa would, and checks the target list it generates: the estimator
# libraries, the program and the estimator's tests are there; nothing that needs MuJoCo or OSMesa is.
# Configuring only (a few seconds): whether those targets compile without the simulator's headers
# is what the `layering` test checks on their include lines. Arguments: SB_SOURCE_DIR, SB_WORK_DIR.
cmake_minimum_required(VERSION 3.18)
file(REMOVE_RECURSE "${SB_WORK_DIR}")

execute_process(COMMAND ${CMAKE_COMMAND} -S "${SB_SOURCE_DIR}" -B "${SB_WORK_DIR}" -DCMAKE_BUILD_TYPE=Release
                        -DSPHEREBENCH_BUILD_SIM=OFF
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "configuring with SPHEREBENCH_BUILD_SIM=OFF failed (${rc}):\n${out}\n${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} --build "${SB_WORK_DIR}" --target help
                RESULT_VARIABLE rc OUTPUT_VARIABLE targets ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "listing the targets failed (${rc}):\n${err}")
endif()

foreach(t sb_core sb_eval sb_vio sb_motion spherebench eskf_filter_test cli_eval_test)
  if(NOT targets MATCHES "\\.\\.\\. ${t}\n")
    message(FATAL_ERROR "SPHEREBENCH_BUILD_SIM=OFF lacks the target ${t}:\n${targets}")
  endif()
endforeach()
foreach(t sb_render sb_sim sequence_generator_test camera_renderer_test cli_vio_test)
  if(targets MATCHES "\\.\\.\\. ${t}\n")
    message(FATAL_ERROR "SPHEREBENCH_BUILD_SIM=OFF still defines ${t}, which needs MuJoCo/OSMesa")
  endif()
endforeach()
file(GLOB_RECURSE link_files "${SB_WORK_DIR}/*/link.txt")
foreach(f ${link_files})
  file(READ "${f}" line)
  if(line MATCHES "mujoco|OSMesa")
    message(FATAL_ERROR "${f} links MuJoCo or OSMesa with SPHEREBENCH_BUILD_SIM=OFF:\n${line}")
  endif()
endforeach()
file(REMOVE_RECURSE "${SB_WORK_DIR}")
message(STATUS "SPHEREBENCH_BUILD_SIM=OFF configures the estimator, the program and their tests, without MuJoCo/OSMesa")
