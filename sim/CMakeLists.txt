# The simulator: MuJoCo scenes rendered off-screen through OSMesa. Uses the estimator's camera
# models (the same code, not a copy).
find_package(mujoco 2.2 REQUIRED CONFIG)
find_package(PkgConfig REQUIRED)
find_package(ZLIB REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

add_library(sb_sim STATIC
  osmesa_context.cpp
  procedural_texture.cpp
  mj_scene.cpp
  face_renderer.cpp
  camera_renderer.cpp
  landmarks.cpp
  sequence_generator.cpp
  scenario.cpp
  dataset_writer.cpp
  png_encoder.cpp
  trajectory.cpp
  imu_synth.cpp
)
add_library(sb::sim ALIAS sb_sim)
target_include_directories(sb_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(sb_sim
  PUBLIC sb::estimator mujoco::mujoco PkgConfig::OSMESA Threads::Threads
  PRIVATE ZLIB::ZLIB sb_warnings sb_sanitize)
