# The estimator library: camera models, rigs and configuration now; panorama, triangulation and
# the filter as they land. Depends only on Eigen, OpenCV and yaml-cpp — never MuJoCo or OSMesa.
add_library(sb_estimator STATIC
  camera/camera.cpp
  config/yaml_reader.cpp
  rig/kalibr_io.cpp
  rig/euroc_io.cpp
  rig/rig_presets.cpp
  panorama/uspm.cpp
  panorama/pano_stitcher.cpp
  frontend/pano_features.cpp
  panorama/inverse_depth_range.cpp
  triangulation/triangulate.cpp
  triangulation/cross_camera_matcher.cpp
  io/euroc_images.cpp
  config/estimator_config.cpp
  io/euroc_csv.cpp
  eval/text_table.cpp
  eval/trajectory.cpp
  eval/pose_covariance.cpp
  eval/alignment.cpp
  eval/chi2.cpp
  eval/metrics.cpp
  eval/plot.cpp
  eval/evaluation.cpp
  eval/eval_report.cpp
  common/chi2.cpp
  eskf/imu_state.cpp
  eskf/imu_propagator.cpp
  eskf/bearing_measurement.cpp
  eskf/schur_update.cpp
  eskf/landmark_triangulation.cpp
  eskf/eskf.cpp
  eskf/joint_update.cpp
  eskf/static_init.cpp
  vio/truth_feature_run.cpp
)
add_library(sb::estimator ALIAS sb_estimator)
target_include_directories(sb_estimator PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sb_estimator
  PUBLIC Eigen3::Eigen yaml-cpp::yaml-cpp ${OpenCV_LIBS}
  PRIVATE sb_warnings sb_sanitize)
target_link_libraries(sb_estimator INTERFACE sb_sanitize)
