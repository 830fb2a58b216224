# EuRoC MAV stereo (rigs/euroc_stereo: 2 x 752x480 pinhole-radtan, ADIS16448 IMU) on a Lissajous
# path in the room. Keys as documented in seeker_omni4_room.yaml and sim/scenario.h.

name: euroc_stereo_room        # output folder name
seed: 2                        # uint64 seed of all random streams
scene: room                    # 6 x 5 x 3 m, centred at the origin, floor z = 0
rig: euroc_stereo              # preset in rigs/
camera_rate_hz: 20             # Hz, as EuRoC (50 000 000 ns)
imu_rate_hz: 200               # Hz, as EuRoC (5 000 000 ns)

trajectory:
  kind: lissajous              # independent sinusoids per axis
  static_start_s: 2.0          # s at rest first
  duration_s: 20.0             # s of motion
  centre_m: [0.0, 0.0, 1.3]    # m
  amplitude_m: [1.8, 1.4, 0.3] # m: x in [-1.8, 1.8], y in [-1.4, 1.4], z in [1.0, 1.6] (>= 0.5 m from the walls)
  frequency_hz: [0.1, 0.15, 0.2]  # Hz per axis
  phase_rad: [0.0, 1.5707963267948966, 0.0]  # rad per axis
  attitude_amplitude_deg: [5.0, 8.0, 15.0]   # deg: roll, pitch, yaw wobble
  attitude_frequency_hz: [0.3, 0.25, 0.2]    # Hz

render:
  supersample: 2               # k x k samples per pixel
  brightness: 1.0              # gain > 0

noise:
  pixel_sigma_px: 0.0          # px: truth tracks stay exact
  imu: true                    # add Kalibr IMU noise

landmarks:
  count: 2000                  # ground-truth landmarks
  min_depth_m: 0.1             # m
  max_depth_m: 20.0            # m

output:
  depth: true                  # camK/depth/<t_ns>.pfm
  masks: true                  # camK/mask/<t_ns>.png
  rgb: false                   # true: also camK/rgb/<t_ns>.png (8-bit colour) beside the gray data/
