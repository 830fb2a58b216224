# Truth matrix scenario: room x rotate (written by make_scenarios.py beside this file; edit
# that, not this).
# Rotation-dominant: a 0.1 m circle, yaw swinging 60 deg, roll and pitch 20 deg.
# In the study (../truth_matrix.yaml) the rig is replaced by each study rig and the seed by each
# study seed.
name: matrix_room_rotate
seed: 1
scene: room
rig: seeker_omni4              # replaced in the study; its IMU (ADIS16448-like) stays
camera_rate_hz: 20
imu_rate_hz: 200
clearance_m: 0.1

trajectory:  # peak horizontal speed 0.09 m/s, peak yaw rate 167 deg/s
  kind: circle
  static_start_s: 1.0
  duration_s: 6.0
  centre_m: [0.0, 0.0, 1.3]
  amplitude_m: [0.1, 0.1, 0.05]
  frequency_hz: [0.15, 0.15, 0.3]
  phase_rad: [0.0, 0.0, 0.0]
  attitude_amplitude_deg: [20.0, 20.0, 60.0]
  attitude_frequency_hz: [0.2, 0.25, 0.3]

render:
  supersample: 1               # the study's cost is its sequences
  brightness: 1.0

noise:
  pixel_sigma_px: 0.0          # the written tracks are exact truth (truth_features adds its own noise)
  imu: true

landmarks:
  count: 2000
  min_depth_m: 0.1
  max_depth_m: 20.0

output:
  depth: true                  # the track variant's truth
  masks: false
  rgb: false
