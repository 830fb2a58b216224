# The updown_mix rig (rigs/updown_mix: a front double sphere, a KB4 looking straight up at the
# ceiling, a pinhole looking straight down at the floor) on the default ellipse in the room: the
# cameras the panorama's poles hold. Keys as in seeker_omni4_room.yaml.

name: updown_mix_room          # output folder name
seed: 1                        # uint64 seed
scene: room                    # 6 x 5 x 3 m, centred at the origin, floor z = 0
rig: updown_mix                # preset in rigs/
camera_rate_hz: 20             # Hz
imu_rate_hz: 200               # Hz

trajectory:
  kind: circle                 # an ellipse in x-y
  static_start_s: 2.0          # s at rest first
  duration_s: 18.0             # s of motion
  centre_m: [0.0, 0.0, 1.2]    # m
  amplitude_m: [1.5, 1.2, 0.2] # m: the floor 1.0-1.4 m below the downward camera, the ceiling 1.6-2.0 m above
  frequency_hz: [0.1, 0.1, 0.2]  # Hz
  phase_rad: [0.0, 0.0, 0.0]   # rad
  attitude_amplitude_deg: [5.0, 5.0, 10.0]   # deg
  attitude_frequency_hz: [0.3, 0.25, 0.2]    # Hz

render:
  supersample: 1               # k x k samples per pixel
  brightness: 1.0              # gain > 0

noise:
  pixel_sigma_px: 0.0          # px
  imu: true                    # add Kalibr IMU noise

landmarks:
  count: 2000                  # ground-truth landmarks
  min_depth_m: 0.1             # m
  max_depth_m: 20.0            # m

output:
  depth: true                  # range depth (the truth of spherebench track)
  masks: false                 # validity masks
  rgb: false                   # true: also camK/rgb/<t_ns>.png (8-bit colour) beside the gray data/
