# Study scenario: the hall (30 x 20 x 8 m): an ellipse, 27 s. The scene, trajectory, rates, IMU and
# landmarks of scenarios/hilti2022_alphasense_hall.yaml, rendered without supersampling (the
# study's cost is its sequences). In a study the rig below is replaced by each study rig and the
# seed by each study seed; the scenario also runs on its own: spherebench sim
# scenarios/studies/hall.yaml -o OUT.

name: study_hall  # output folder name
seed: 4                        # uint64 seed
scene: hall                    # 30 x 20 x 8 m, centred at the origin, floor z = 0
rig: hilti2022_alphasense      # preset in rigs/
camera_rate_hz: 20             # Hz
imu_rate_hz: 200               # Hz, the preset's imu.yaml update_rate

trajectory:
  kind: circle                 # an ellipse in x-y
  static_start_s: 2.0          # s at rest first
  duration_s: 25.0             # s of motion
  centre_m: [0.0, 0.0, 1.5]    # m: handheld height
  amplitude_m: [8.0, 5.0, 0.3] # m: x in [-8, 8], y in [-5, 5], z in [1.2, 1.8] (far from the walls)
  frequency_hz: [0.04, 0.04, 0.2]  # Hz: one revolution in 25 s (~1.7 m/s)
  phase_rad: [0.0, 0.0, 0.0]   # rad
  attitude_amplitude_deg: [5.0, 5.0, 10.0]   # deg
  attitude_frequency_hz: [0.3, 0.25, 0.2]    # Hz

render:
  supersample: 1               # k x k samples per pixel
  brightness: 1.0              # gain > 0
  brightness_schedule:         # an illumination change: dim to 60 % between 10 s and 14 s, back by 18 s
    - {t_s: 10.0, gain: 1.0}
    - {t_s: 14.0, gain: 0.6}
    - {t_s: 18.0, gain: 1.0}

noise:
  pixel_sigma_px: 0.0          # px
  imu: true                    # add Kalibr IMU noise

landmarks:
  count: 4000                  # more landmarks for the larger scene
  min_depth_m: 0.1             # m
  max_depth_m: 40.0            # m

output:
  depth: false                 # range depth
  masks: false                 # validity masks
  rgb: false                   # true: also camK/rgb/<t_ns>.png (8-bit colour) beside the gray data/
