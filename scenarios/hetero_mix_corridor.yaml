# The heterogeneous rig (rigs/hetero_mix: pinhole stereo, a KB4 side camera, a double-sphere rear
# camera) on a flat ellipse along the corridor. Keys as in seeker_omni4_room.yaml.

name: hetero_mix_corridor      # output folder name
seed: 6                        # uint64 seed
scene: corridor                # 20 m along x, 2 m wide, 2.5 m high, centred at the origin, floor z = 0
rig: hetero_mix                # preset in rigs/
camera_rate_hz: 20             # Hz
imu_rate_hz: 200               # Hz

trajectory:
  kind: circle                 # an ellipse in x-y
  static_start_s: 2.0          # s at rest first
  duration_s: 20.0             # s of motion
  centre_m: [0.0, 0.0, 1.2]    # m
  amplitude_m: [5.0, 0.4, 0.2] # m: x in [-5, 5], y in [-0.4, 0.4] (>= 0.6 m from the side walls), z in [1.0, 1.4]
  frequency_hz: [0.05, 0.05, 0.2]  # Hz: one revolution in 20 s (~1.6 m/s on the long sides)
  phase_rad: [0.0, 0.0, 0.0]   # rad
  attitude_amplitude_deg: [5.0, 5.0, 10.0]   # deg
  attitude_frequency_hz: [0.3, 0.25, 0.2]    # Hz

render:
  supersample: 2               # k x k samples per pixel
  brightness: 1.0              # gain > 0

noise:
  pixel_sigma_px: 0.0          # px
  imu: true                    # add Kalibr IMU noise

landmarks:
  count: 3000                  # ground-truth landmarks
  min_depth_m: 0.1             # m
  max_depth_m: 25.0            # m

output:
  depth: true                  # range depth
  masks: true                  # validity masks
  rgb: false                   # true: also camK/rgb/<t_ns>.png (8-bit colour) beside the gray data/
