# Study scenario: the corridor (20 x 2 x 2.5 m): one pass down and back, 27 s. The scene,
# trajectory, rates, IMU and landmarks of scenarios/quad_fisheye_omni_corridor.yaml, rendered
# without supersampling (the study's cost is its sequences). In a study the rig below is replaced
# by each study rig and the seed by each study seed; the scenario also runs on its own: spherebench
# sim scenarios/studies/corridor.yaml -o OUT.

name: study_corridor  # output folder name
seed: 5                        # uint64 seed
scene: corridor                # 20 m along x, 2 m wide, 2.5 m high, centred at the origin, floor z = 0
rig: quad_fisheye_omni         # preset in rigs/
camera_rate_hz: 20             # Hz
imu_rate_hz: 200               # Hz

trajectory:
  kind: lissajous              # independent sinusoids per axis
  static_start_s: 2.0          # s at rest first
  duration_s: 25.0             # s of motion: one pass down and back
  centre_m: [0.0, 0.0, 1.25]   # m: mid-height
  amplitude_m: [6.0, 0.3, 0.15]  # m: x in [-6, 6] (walls at +-10), y in [-0.3, 0.3] (walls at +-1), z in [1.1, 1.4] (floor 0, ceiling 2.5)
  frequency_hz: [0.04, 0.2, 0.25]  # Hz: ~1.5 m/s along x, weaving across
  phase_rad: [0.0, 1.5707963267948966, 0.0]  # rad: the y phase keeps x and y from stopping together (at phase 0 both velocities vanish at t = 6.25 s and the heading is undefined)
  attitude_amplitude_deg: [5.0, 5.0, 10.0]   # deg
  attitude_frequency_hz: [0.3, 0.25, 0.2]    # Hz

render:
  supersample: 1               # k x k samples per pixel
  brightness: 1.0              # gain > 0

noise:
  pixel_sigma_px: 0.0          # px
  imu: true                    # add Kalibr IMU noise

landmarks:
  count: 3000                  # ground-truth landmarks
  min_depth_m: 0.1             # m
  max_depth_m: 25.0            # m

output:
  depth: false                 # range depth
  masks: false                 # validity masks
  rgb: false                   # true: also camK/rgb/<t_ns>.png (8-bit colour) beside the gray data/
