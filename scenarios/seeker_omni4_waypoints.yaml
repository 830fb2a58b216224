# Waypoints example: the seeker_omni4 rig through hand-placed poses in the room. The trajectory
# passes through (or near, for an approximating spline) each pose in order; t_s counts from the
# end of the static start, starts at 0 and strictly increases; the motion lasts until the last
# t_s. At least 4 waypoints. Other keys as in seeker_omni4_room.yaml.

name: seeker_omni4_waypoints   # output folder name
seed: 7                        # uint64 seed
scene: room                    # 6 x 5 x 3 m, centred at the origin, floor z = 0
rig: seeker_omni4              # preset in rigs/
camera_rate_hz: 20             # Hz
imu_rate_hz: 200               # Hz

trajectory:
  kind: waypoints              # a spline through the poses below
  static_start_s: 2.0          # s at rest at the first waypoint
  waypoints:                   # t_s [s], p_m [x, y, z] in metres (world), rpy_deg [roll, pitch, yaw] in degrees (ZYX)
    - {t_s: 0.0,  p_m: [-1.5, -1.2, 1.2], rpy_deg: [0.0, 0.0, 0.0]}
    - {t_s: 4.0,  p_m: [1.5, -1.2, 1.3],  rpy_deg: [3.0, -2.0, 45.0]}
    - {t_s: 8.0,  p_m: [1.5, 1.2, 1.1],   rpy_deg: [-3.0, 2.0, 135.0]}
    - {t_s: 12.0, p_m: [-1.5, 1.2, 1.4],  rpy_deg: [2.0, 3.0, 225.0]}
    - {t_s: 16.0, p_m: [-1.3, -1.2, 1.2], rpy_deg: [0.0, 0.0, 360.0]}
    - {t_s: 18.0, p_m: [0.0, 0.0, 1.2],   rpy_deg: [0.0, 0.0, 360.0]}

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
