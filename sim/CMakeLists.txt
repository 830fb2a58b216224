# The simulator side, lowest first:
#   sb::motion  spherebench/motion/  trajectories and IMU synthesis (Eigen and sb::core only; always
#                                    built, since the filter's tests drive it with exact motion)
#   sb::render  spherebench/render/  OSMesa context, MuJoCo scene, face and camera renderers,
#                                    landmark visibility
#   sb::sim     spherebench/sim/     scenario files, sequence generation, the EuRoC/Kalibr writer
#   sb::study   spherebench/study/   rig what-if studies: study files, cells, results (above the
#                                    simulator and the estimator, which its cells run)
sb_add_library(motion
  spherebench/motion/imu_synth.cpp
  spherebench/motion/trajectory.cpp
)
target_link_libraries(sb_motion PUBLIC sb::core)

if(SPHEREBENCH_BUILD_SIM)
  find_package(mujoco 2.2 REQUIRED CONFIG)
  find_package(PkgConfig REQUIRED)
  find_package(ZLIB REQUIRED)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

  sb_add_library(render
    spherebench/render/camera_renderer.cpp
    spherebench/render/face_plan.cpp
    spherebench/render/face_renderer.cpp
    spherebench/render/clearance.cpp
    spherebench/render/exposure_renderer.cpp
    spherebench/render/landmarks.cpp
    spherebench/render/mj_scene.cpp
    spherebench/render/osmesa_context.cpp
    spherebench/render/procedural_texture.cpp
  )
  target_link_libraries(sb_render PUBLIC sb::motion sb::core mujoco::mujoco PkgConfig::OSMESA
    Threads::Threads)

  sb_add_library(sim
    spherebench/sim/camera_effects.cpp
    spherebench/sim/dataset_writer.cpp
    spherebench/sim/faults.cpp
    spherebench/sim/png_encoder.cpp
    spherebench/sim/scenario.cpp
    spherebench/sim/scenario_fields.cpp
    spherebench/sim/sequence_generator.cpp
    spherebench/sim/sim_run.cpp
  )
  target_link_libraries(sb_sim PUBLIC sb::render sb::motion sb::core Threads::Threads
    PRIVATE ZLIB::ZLIB)

  sb_add_library(study
    spherebench/study/study_config.cpp
    spherebench/study/study_cells.cpp
    spherebench/study/study_cell_run.cpp
    spherebench/study/study_report.cpp
    spherebench/study/study_run.cpp
    spherebench/study/study_slurm.cpp
  )
  target_link_libraries(sb_study PUBLIC sb::sim sb::vio sb::core Threads::Threads)
endif()
