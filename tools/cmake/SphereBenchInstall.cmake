# `cmake --install`: the estimator-side libraries (SphereBench::core, ::eval, ::vio, ::motion) with
# their headers under include/spherebench/, the spherebench program, the data it reads
# (share/spherebench/{rigs,models,scenarios}) and a CMake package, so that a downstream project can
#   find_package(SphereBench REQUIRED)
#   target_link_libraries(app PRIVATE SphereBench::vio)
# The simulator's libraries (render, sim) are used through the program and are not exported.
include(CMakePackageConfigHelpers)
set(SB_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/SphereBench)
set(SB_EXPORTED_LAYERS core eval vio motion)

foreach(layer IN LISTS SB_EXPORTED_LAYERS)
  get_property(dir GLOBAL PROPERTY SB_LAYER_DIR_${layer})
  install(DIRECTORY ${dir}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/spherebench/${layer}
    FILES_MATCHING PATTERN "*.h")
  list(APPEND sb_exported_targets sb_${layer})
endforeach()
install(TARGETS ${sb_exported_targets} EXPORT SphereBenchTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT SphereBenchTargets NAMESPACE SphereBench:: DESTINATION ${SB_CMAKE_DIR})

install(TARGETS spherebench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY rigs models scenarios DESTINATION ${SPHEREBENCH_DATA_SUBDIR}
  PATTERN "*.py" EXCLUDE PATTERN "__pycache__" EXCLUDE)

configure_package_config_file(tools/cmake/SphereBenchConfig.cmake.in
  ${PROJECT_BINARY_DIR}/SphereBenchConfig.cmake INSTALL_DESTINATION ${SB_CMAKE_DIR}
  PATH_VARS SPHEREBENCH_DATA_SUBDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/SphereBenchConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/SphereBenchConfig.cmake
  ${PROJECT_BINARY_DIR}/SphereBenchConfigVersion.cmake DESTINATION ${SB_CMAKE_DIR})
