# The estimator side: three libraries whose link lines are the layering, lowest first. None of them
# depends on MuJoCo or OSMesa.
#   sb::core  spherebench/core/  common types and records, geometry, camera models, rigs and their
#                                calibration files, dataset and table readers, the YAML reader
#   sb::eval  spherebench/eval/  trajectories, alignment, ATE/RPE/NEES, reports and plots
#   sb::vio   spherebench/vio/   panorama, front-end features, triangulation, the ESKF, the runs
#                                that drive them, and the estimator configuration above them all
sb_add_library(core
  spherebench/core/camera/camera.cpp
  spherebench/core/common/chi2.cpp
  spherebench/core/io/data_dirs.cpp
  spherebench/core/io/euroc_csv.cpp
  spherebench/core/io/euroc_images.cpp
  spherebench/core/io/pfm.cpp
  spherebench/core/io/number_text.cpp
  spherebench/core/io/read_report.cpp
  spherebench/core/io/text_table.cpp
  spherebench/core/io/yaml_reader.cpp
  spherebench/core/io/text_file.cpp
  spherebench/core/io/yaml_writer.cpp
  spherebench/core/rig/dataset_rig.cpp
  spherebench/core/rig/euroc_io.cpp
  spherebench/core/rig/kalibr_io.cpp
  spherebench/core/rig/camera_queries.cpp
  spherebench/core/rig/rig_presets.cpp
  spherebench/core/rig/random_rig.cpp
  spherebench/core/rig/ring_rig.cpp
  spherebench/core/rig/rig_summary.cpp
)
target_link_libraries(sb_core PUBLIC Eigen3::Eigen yaml-cpp::yaml-cpp ${OpenCV_LIBS})

sb_add_library(eval
  spherebench/eval/alignment.cpp
  spherebench/eval/chi2.cpp
  spherebench/eval/eval_report.cpp
  spherebench/eval/eval_run.cpp
  spherebench/eval/evaluation.cpp
  spherebench/eval/metrics.cpp
  spherebench/eval/plot.cpp
  spherebench/eval/pose_covariance.cpp
  spherebench/eval/trajectory.cpp
)
target_link_libraries(sb_eval PUBLIC sb::core)

sb_add_library(vio
  spherebench/vio/config/estimator_config.cpp
  spherebench/vio/config/make_frontend.cpp
  spherebench/vio/eskf/bearing_measurement.cpp
  spherebench/vio/eskf/dynamic_init.cpp
  spherebench/vio/eskf/eskf.cpp
  spherebench/vio/eskf/imu_propagator.cpp
  spherebench/vio/eskf/imu_state.cpp
  spherebench/vio/eskf/joint_update.cpp
  spherebench/vio/eskf/schur_update.cpp
  spherebench/vio/eskf/static_init.cpp
  spherebench/vio/eskf/zero_velocity.cpp
  spherebench/vio/frontend/depth_filter.cpp
  spherebench/vio/frontend/essential_ransac.cpp
  spherebench/vio/frontend/frontend.cpp
  spherebench/vio/frontend/grid_top_up.cpp
  spherebench/vio/frontend/hofa_tracker.cpp
  spherebench/vio/frontend/image_pyramid.cpp
  spherebench/vio/frontend/klt_tracker.cpp
  spherebench/vio/frontend/pano_features.cpp
  spherebench/vio/frontend/pano_geometry.cpp
  spherebench/vio/frontend/patch_align.cpp
  spherebench/vio/frontend/patch_warp.cpp
  spherebench/vio/panorama/inverse_depth_range.cpp
  spherebench/vio/panorama/pano_stitcher.cpp
  spherebench/vio/panorama/uspm.cpp
  spherebench/vio/pipeline/coverage_outputs.cpp
  spherebench/vio/pipeline/filter_run.cpp
  spherebench/vio/pipeline/input_screening.cpp
  spherebench/vio/pipeline/pano_outputs.cpp
  spherebench/vio/pipeline/pano_run.cpp
  spherebench/vio/pipeline/track_run.cpp
  spherebench/vio/pipeline/tracking_health.cpp
  spherebench/vio/pipeline/truth_feature_run.cpp
  spherebench/vio/pipeline/vio_outputs.cpp
  spherebench/vio/pipeline/vio_run.cpp
  spherebench/vio/triangulation/coverage.cpp
  spherebench/vio/triangulation/cross_camera_matcher.cpp
  spherebench/vio/triangulation/triangulate.cpp
)
target_link_libraries(sb_vio PUBLIC sb::eval sb::core)
