# Truth matrix scenario: plain x hover (written by make_scenarios.py beside this file; edit
# that, not this).
# Hovering: waypoints 5-15 cm apart, each held about a second, yawing 30 deg between them.
# In the study (../truth_matrix.yaml) the rig is replaced by each study rig and the seed by each
# study seed.
name: matrix_plain_hover
seed: 1
scene: plain
rig: seeker_omni4              # replaced in the study; its IMU (ADIS16448-like) stays
camera_rate_hz: 20
imu_rate_hz: 200
clearance_m: 0.1

trajectory:
  kind: waypoints
  static_start_s: 1.0
  waypoints:
    - {t_s: 0.0, p_m: [0.0, 0.0, 1.3], rpy_deg: [0.0, 0.0, 0.0]}
    - {t_s: 1.0, p_m: [0.0, 0.0, 1.3], rpy_deg: [0.0, 0.0, 0.0]}
    - {t_s: 1.8, p_m: [0.1, 0.05, 1.35], rpy_deg: [0.0, 0.0, 30.0]}
    - {t_s: 2.8, p_m: [0.1, 0.05, 1.35], rpy_deg: [0.0, 0.0, 30.0]}
    - {t_s: 3.6, p_m: [0.0, 0.15, 1.25], rpy_deg: [0.0, 0.0, 60.0]}
    - {t_s: 4.6, p_m: [0.0, 0.15, 1.25], rpy_deg: [0.0, 0.0, 60.0]}
    - {t_s: 5.4, p_m: [-0.1, 0.0, 1.3], rpy_deg: [0.0, 0.0, 30.0]}
    - {t_s: 6.0, p_m: [-0.1, 0.0, 1.3], rpy_deg: [0.0, 0.0, 30.0]}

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
