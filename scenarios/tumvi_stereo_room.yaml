# TUM-VI stereo (rigs/tumvi_stereo: 2 x 512x512 pinhole-equidistant fisheyes, BMI160 IMU) on a
# figure-8 in the room, as in the TUM-VI room sequences. Keys as in seeker_omni4_room.yaml.

name: tumvi_stereo_room        # output folder name
seed: 3                        # uint64 seed
scene: room                    # 6 x 5 x 3 m, centred at the origin, floor z = 0
rig: tumvi_stereo              # preset in rigs/
camera_rate_hz: 20             # Hz, as TUM-VI
imu_rate_hz: 200               # Hz, as TUM-VI

trajectory:
  kind: figure8                # a lemniscate in x-y, bobbing in z
  static_start_s: 2.0          # s at rest first
  duration_s: 20.0             # s of motion (two figure-8 loops at 0.1 Hz)
  centre_m: [0.0, 0.0, 1.4]    # m
  amplitude_m: [2.0, 1.2, 0.2] # m: x in [-2.0, 2.0], y in [-1.2, 1.2], z in [1.2, 1.6] (>= 0.5 m from the walls)
  frequency_hz: [0.1, 0.2, 0.15]  # Hz per axis
  phase_rad: [0.0, 0.0, 0.0]   # rad
  attitude_amplitude_deg: [8.0, 8.0, 20.0]   # deg: handheld-like wobble
  attitude_frequency_hz: [0.4, 0.35, 0.25]   # Hz

render:
  supersample: 2               # k x k samples per pixel
  brightness: 1.0              # gain > 0

noise:
  pixel_sigma_px: 0.0          # px
  imu: true                    # add Kalibr IMU noise

landmarks:
  count: 2000                  # ground-truth landmarks
  min_depth_m: 0.1             # m
  max_depth_m: 20.0            # m

output:
  depth: true                  # range depth
  masks: true                  # validity masks
  rgb: false                   # true: also camK/rgb/<t_ns>.png (8-bit colour) beside the gray data/
