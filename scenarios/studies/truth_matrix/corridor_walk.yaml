# Truth matrix scenario: corridor x walk (written by make_scenarios.py beside this file; edit
# that, not this).
# A slow walk, ~0.6 m/s, with a walker's bob and sway.
# In the study (../truth_matrix.yaml) the rig is replaced by each study rig and the seed by each
# study seed.
name: matrix_corridor_walk
seed: 1
scene: corridor
rig: seeker_omni4              # replaced in the study; its IMU (ADIS16448-like) stays
camera_rate_hz: 20
imu_rate_hz: 200
clearance_m: 0.1

trajectory:  # peak horizontal speed 0.63 m/s, peak yaw rate 13 deg/s
  kind: lissajous
  static_start_s: 1.0
  duration_s: 6.0
  centre_m: [0.0, 0.0, 1.3]
  amplitude_m: [5.0, 0.2, 0.03]
  frequency_hz: [0.02, 0.1, 1.8]
  phase_rad: [0.0, 1.5707963267948966, 0.0]
  attitude_amplitude_deg: [3.0, 3.0, 5.0]
  attitude_frequency_hz: [0.9, 1.8, 0.3]

render:
  supersample: 1               # the study's cost is its sequences
  brightness: 1.0

noise:
  pixel_sigma_px: 0.0          # the written tracks are exact truth (truth_features adds its own noise)
  imu: true

landmarks:
  count: 2000
  min_depth_m: 0.1
  max_depth_m: 25.0

output:
  depth: true                  # the track variant's truth
  masks: false
  rgb: false
