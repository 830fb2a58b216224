# THE DEFAULT SCENARIO: the Seeker OMNI-D-like four-fisheye rig (rigs/seeker_omni4) flying an
# ellipse around the room centre. About 20 s in all: a 2 s static start, then 18 s of motion.
# Read by sim/scenario.h (load_scenario); every key is listed there with its default and range.
# Required keys: name, scene, rig, trajectory.kind. Unknown keys are errors.

name: seeker_omni4_room        # names the output folder; letters, digits, '_', '-', '.'
seed: 1                        # uint64: seeds every random stream (IMU noise, landmarks); same seed = same files
scene: room                    # room | corridor | hall | tiles -> models/<scene>.xml; room: 6 x 5 x 3 m, centred at the origin, floor z = 0
rig: seeker_omni4              # a preset in rigs/ or a Kalibr camchain path relative to this file
# imu: path/to/imu.yaml        # Kalibr imu.yaml relative to this file (default: the preset's imu.yaml)
camera_rate_hz: 20             # Hz; 1e9 / rate must be a whole number of ns (20 -> 50 000 000 ns)
imu_rate_hz: 200               # Hz; same rule (200 -> 5 000 000 ns); default: the imu.yaml update_rate
clearance_m: 0.1               # m >= 0: every camera centre stays this far from the scene's geometry (and inside a
                               # closed scene) along the whole trajectory, checked at the IMU rate before anything is
                               # written; a trajectory that does not is refused naming the time, camera and geom
                               # (spherebench sim --allow-collisions renders it anyway)

trajectory:                    # motion of the body (= IMU) frame in the world (z up)
  kind: circle                 # circle | figure8 | lissajous | waypoints
  static_start_s: 2.0          # s >= 0: at rest at the start pose first (initialisation)
  duration_s: 18.0             # s > 0: the moving part, after the static start
  centre_m: [0.0, 0.0, 1.2]    # m: the room centre at 1.2 m height
  amplitude_m: [1.5, 1.2, 0.2] # m >= 0: x, y radii and z bobbing; x in [-1.5, 1.5], y in [-1.2, 1.2], z in [1.0, 1.4] (>= 0.5 m from every wall)
  frequency_hz: [0.1, 0.1, 0.2]  # Hz >= 0: revolution rate (x), y, z bobbing; 0.1 Hz ~ 0.9 m/s on this ellipse
  phase_rad: [0.0, 0.0, 0.0]   # rad: per-axis phase
  attitude_amplitude_deg: [5.0, 5.0, 10.0]   # deg >= 0: roll, pitch, yaw wobble on top of facing the direction of travel
  attitude_frequency_hz: [0.3, 0.25, 0.2]    # Hz >= 0: roll, pitch, yaw wobble rates

render:
  supersample: 1               # int 1-4: k x k samples per output pixel (anti-aliasing); 1 keeps the
                               # default run above 0.5x real time on 2 cores (2 gives ~0.2x)
  brightness: 1.0              # > 0: global brightness gain
  brightness_schedule: []      # [{t_s, gain > 0}], t_s from the sequence start, strictly increasing; linear in between
  camera_gains: []             # [gain > 0 per camera] or []: a fixed exposure factor per camera

noise:
  pixel_sigma_px: 0.0          # px >= 0: for consumers of tracks.csv; the written tracks are exact truth
  imu: true                    # true: add the Kalibr white noise and bias random walk to imu0/data.csv

landmarks:
  count: 2000                  # int >= 0: ground-truth landmarks on the scene surfaces (landmarks.csv)
  min_depth_m: 0.1             # m > 0: observed in tracks.csv only at ranges in [min, max]
  max_depth_m: 20.0            # m > min_depth_m

output:
  images: true                 # false: tracks only (truth tracks, IMU, ground truth; nothing rendered or listed in
                               # camK/data.csv): fast sequences for the back-end (vio --truth-features)
  depth: false                 # per-frame range depth, camK/depth/<t_ns>.pfm (off here: 1.2 MB per image,
                               # ~1.9 GB for this 20 s run; the other scenarios write it)
  masks: false                 # per-frame validity masks, camK/mask/<t_ns>.png
  rgb: false                   # true: also camK/rgb/<t_ns>.png (8-bit colour) beside the gray data/

# Sensor effects: all off unless asked (an ideal global-shutter camera exposing for an instant at its
# stamp). Each key takes one value for every camera or a list of one per camera. The truth of every
# frame is written to mav0/camK/frames_truth.csv (t_ns, t_capture_ns on the IMU clock, exposure_ns,
# line_delay_ns, gain, fault).
# cameras:
#   timeshift_cam_imu_s: 0.0   # s within +-1: Kalibr's t_imu = t_cam + shift, written to the camchain (default: the rig's)
#   frame_jitter_s: 0.0        # s >= 0: sigma of a seeded Gaussian offset of each frame's true capture instant from
#                              # its stamp (truncated at 3 sigma); the stamps stay on the 20 Hz grid
#   exposure_s: 0.0            # s >= 0: motion blur, the mean of blur_samples sub-frames across the exposure; the
#                              # stamp is the middle of the exposure
#   blur_samples: 5            # odd 3-63 (the middle sub-frame lies at mid exposure and gives depth and mask)
#   line_delay_s: 0.0          # s >= 0: rolling shutter, row v read out at t_capture + v * line_delay (row 0 at the
#                              # stamp, Kalibr's convention); written to the camchain as line_delay (default: the rig's)
#   shutter_bands: 16          # 1-256: row bands rendered at their own times (8 rows per band: < 0.1 px at 90 deg/s)
#   vignetting: 0.0            # k in [0, 1]: each pixel times max(0, 1 - k rho^2), rho = distance from the principal
#                              # point over that of the farthest image corner
#   gain_schedules: [[], [{t_s: 5, gain: 1}, {t_s: 6, gain: 1.5}], [], []]   # one schedule per camera ([]: none),
#                              # its exposure gain over time on top of render.brightness_schedule and camera_gains
#   auto_exposure: {target_mean: 110, time_constant_s: 0.3, min_gain: 0.25, max_gain: 4}   # per-camera gain that
#                              # follows target / (last frame's mean) with a lag (absent: off; the gains are truth)
#
# Faults, written as a faulty logger writes them and listed in faults.csv (sensor, kind, t_ns, detail). Times are
# seconds from the start of the sequence; a fault at t hits the first IMU sample / camera frame at or after t.
# faults:
#   imu:
#     duplicate_at_s: [4.0]            # the row written twice with the same stamp
#     out_of_order_at_s: [5.0]         # the row and the next written in swapped order
#     nan_at_s: [6.0]                  # the six readings written as nan
#     gaps: [{at_s: 7.0, duration_s: 0.05}]   # the rows in [at, at + duration) not written
#     saturation: {gyro_radps: 0.0, accel_mps2: 0.0}   # every reading clipped to +-range (0: no clip)
#   cameras:
#     - camera: 1
#       dropped_at_s: [8.0]            # listed in data.csv, the image file absent
#       dead: [{from_s: 9.0, to_s: 10.0}]   # no rows and no files in the span
#       black_at_s: [11.0]             # the image all 0 (no truth tracks for it)
#       saturated_at_s: [12.0]         # the image all 255 (no truth tracks)
#       delay_s: 0.0                   # every frame captured this much later than its stamp and the camchain say
# spherebench vio skips and counts each (see README, "Faults"): the IMU reader skips repeated, out-of-order and
# non-finite rows; gaps are bridged with the covariance grown; readings at inputs.gyro_range_radps /
# accel_range_mps2 are removed as saturated; black and saturated images are screened out; a frame goes on
# without the cameras that have no image there.
