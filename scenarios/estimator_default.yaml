# SphereBench estimator configuration: every key at its default (spherebench/vio/config/estimator_config.h).
# A missing section or key keeps its default; a present key must be valid; unknown keys are errors.
# Override single keys on the command line with --set section.key=value.

panorama:
  radius_m: 5          # m, > 0: sphere radius = the scene depth the panorama assumes
  fov_h_deg: 360       # deg, (0, 360]: azimuth span of the equirectangular image
  fov_v_deg: 180       # deg, (0, 180]: elevation span
  width_px: 1536       # px, [1, 16384]: panorama width (columns span exactly fov_h_deg)
  height_px: 768       # px, [1, 16384]: panorama height (rows span exactly fov_v_deg)
  # T_body_pano: pose of the panorama frame P in the body (IMU) frame, p_body = T_body_pano * p_pano,
  # a rigid 4x4 as 4 rows (Kalibr style). Absent (the default): P at the body origin, oriented like
  # cam0 (z along cam0's optical axis, y along cam0's down). Example, P = body frame:
  # T_body_pano:
  #   - [1, 0, 0, 0]
  #   - [0, 1, 0, 0]
  #   - [0, 0, 1, 0]
  #   - [0, 0, 0, 1]

features:
  fast_threshold: 20   # grey levels, integer [1, 255]: FAST corner intensity threshold
  cell_px: 24          # px, integer >= 4: side of a square detection grid cell
  max_per_cell: 1      # count, integer >= 1: features kept per grid cell
  border_px: 8         # px, integer >= 0: margin along the image border without detections

eskf:                  # the filter (spherebench/vio/eskf/eskf.h)
  window: 4            # clones, integer [2, 32]: sliding-window length N (SchurVINS: 4)
  policy: once         # once | window: each observation used once (MSCKF, consistent) or re-stacked every frame (SchurVINS)
  residual: bearing_3d # bearing_3d | tangent_2d: the paper's 3-D bearing residual or its 2-D tangent-plane form
  pixel_sigma_px: 1    # px, > 0: feature position noise, mapped through each camera's own Jacobian
  chi2_probability: 0.99           # (0, 1): per-landmark chi-square gate quantile (2 dof per observation - 3)
  post_update_outlier_sigma: 4     # sigmas, > 0: the paper's post-update angular threshold
  min_parallax_deg: 1              # deg, [0, 90): landmarks need this much parallax to be used
  min_depth_m: 0.1                 # m, > 0: nearest usable landmark
  max_depth_m: 100                 # m, > min_depth_m: farthest usable landmark
  triangulation_outlier_sigma: 5   # sigmas, > 0: rays dropped while triangulating a landmark
  max_landmarks_per_update: 0      # integer >= 0: 0 = all; else the first ones by landmark id
  max_imu_step_s: 0.02             # s, > 0: longer IMU gaps are sub-stepped
  max_imu_gap_s: 0.05              # s, > 0: longer sample intervals are reported as gaps, covariance grown over them
  imu_gap_gyro_noise: 0.3          # rad/s/sqrt(Hz), >= 0: extra gyro noise density over a gap (unseen rotation)
  imu_gap_accel_noise: 0.3         # m/s^2/sqrt(Hz), >= 0: extra accelerometer noise density over a gap
  gravity_mps2: 9.81               # m/s^2, > 0: gravity is (0, 0, -gravity_mps2) in the world
  estimate_time_offset: false      # true | false: estimate one camera-IMU time offset of the rig's images online (in the state; OpenVINS' calib_cam_timeoffset)
  time_offset_sigma_s: 0.005       # s, > 0: its prior standard deviation around the calibration's timeshift
  rolling_shutter: true            # true | false: time each observation at its row for cameras whose camchain gives a line_delay (row 0 at the stamp)

frontend:              # the image front-end; HOFA's keys unprefixed (detector: features), KLT's prefixed klt_
  kind: hofa                       # hofa | klt: HOFA on the panorama (frontend/hofa_tracker.h) or KLT per camera (frontend/klt_tracker.h)
  pyramid_levels: 4                # integer [1, 8]: panorama pyramid levels (2x2 means)
  cell_px: 48                      # px, integer >= 8: one tracked point per cell of the panorama
  max_features: 1000               # integer >= 1: points alive at most, in all ...
  max_features_per_camera: 75      # integer >= 1: ... and per camera present (the seeker rig: 4 x 75 = 300; a stereo pair 150)
  max_failures: 3                  # integer >= 0: a point failing more frames in a row is dropped (SVO: 10, which starves the budget here)
  max_elevation_deg: 70            # deg, (0, 90]: beyond this latitude the panorama is not aligned on (pole stretch): points there are tracked in their cameras' own images (multi_camera), else not at all
  multi_camera: true               # true | false: observe each point in every camera whose image holds it, aligned in that camera's image (false: one observation per point, on the panorama)
  verify_gate_px: 2                # px, > 0: a seed's observation, and any in a camera other than the anchor's, lies within this of the epipolar segment its range (mu +- 2 sigma) allows
  withhold_span_px: 6              # px, > 0: an observation whose segment is longer (the range does not pin the pixel) only feeds the depth filter
  keyframe_min_tracked: 120        # integer >= 0: a keyframe when fewer points are observed
  keyframe_min_angle_deg: 5        # deg, > 0: ... or when their median viewing angle changed more than this since the last keyframe
  min_depth_m: 0.3                 # m, > 0: depth interval of a seed without a cross-camera triangulation
  max_depth_m: 50                  # m, > min_depth_m
  epipolar_step_px: 0.7            # px, > 0: seed search step along the epipolar curve (SVO: 0.7)
  epipolar_max_steps: 150          # integer >= 1: longer curves are sampled with this many steps
  max_mean_sq_diff: 400            # grey^2, > 0: best ZMSSD per pixel accepted along the curve
  pixel_error: 1                   # panorama px, > 0: angular error of a seed measurement (its tau)
  clahe: false                     # true | false: CLAHE on each camera image before stitching
  range_filter: true               # true | false: HOFA's adaptive inverse-depth range narrows the cross-camera search (false: the whole depth domain, the ablation)
  align_max_iterations: 10         # integer [1, 100]: patch alignment iterations per level (SVO: 10)
  align_converged_step_px: 0.03    # px, > 0: converged when a step is below this (SVO: 0.03)
  align_max_shift_px: 16           # px, > 0: farther from the prediction is rejected (SVO: 16)
  align_estimate_gain: true        # true | false: photometric gain estimated (offset always)
  align_coarse_levels: 1           # integer [0, 7]: pyramid levels above the search level aligned first
  seed_convergence_fraction: 0.005 # (0, 1): a seed converges at sigma < fraction x its interval width (SVO: 1/200)
  klt_window_px: 15                # px, integer [3, 101]: Lucas-Kanade window side (OpenVINS: 15)
  klt_pyramid_levels: 5            # integer [0, 8]: pyramid levels above the image (OpenCV maxLevel; OpenVINS: 5)
  klt_max_iterations: 30           # integer [1, 1000]: LK iterations per level at most (OpenVINS: 30) ...
  klt_epsilon: 0.01                # px, > 0: ... or until a step is below this (OpenVINS: 0.01)
  klt_max_features_per_camera: 200 # integer [1, 100000]: tracks per camera at most (OpenVINS num_pts on EuRoC: 200)
  klt_grid_cells: 5                # integer [1, 64]: top-up grid of N x N cells per image (OpenVINS: 5 x 5)
  klt_fast_threshold: 20           # grey levels, integer [1, 255]: FAST threshold of the top-up (OpenVINS: 20)
  klt_min_distance_px: 10          # px, [1, 1000]: no two tracks of a camera closer (OpenVINS min_px_dist: 10)
  klt_forward_backward_px: 0.5     # px, > 0: tracked back, a point must return this close to where it started
  klt_ransac_angle_deg: 0.25       # deg, (0, 90): essential-matrix RANSAC on bearings, inlier angle to the epipolar plane (0.65 px at 150 px/rad)
  klt_threads: 1                   # integer [0, 64]: workers over the cameras (0: one per camera); the output does not depend on it

health:                # tracking-loss detection on images (spherebench vio)
  min_observations: 10             # integer >= 0: tracking is lost when fewer points are observed ... (0: never)
  lost_frames: 5                   # integer >= 1: ... in this many frames in a row; the front-end is then reset
  max_rejected_fraction: 0.25      # (0, 1]: ... or when the chi-square gate rejects more of the landmarks tested over the last lost_frames frames, pooled (healthy runs: at most 0.074 per frame; 1: never) ...
  min_tested: 5                    # integer >= 1: ... counting frames that test at least this many landmarks
  reinitialize: true               # true|false: after a loss the filter starts afresh from the next frames (static if at rest, else dynamic), position and yaw kept; false: it carries on with the IMU

init:                  # the static initialisation (spherebench vio --init static|auto)
  window_s: 1                      # s, > 0: the first window of IMU data, at rest
  block_s: 0.1                     # s, (0, window_s/4]: the stillness test compares the means of blocks this long (vibration averages out inside)
  max_accel_std_mps2: 0.2          # m/s^2, > 0: limit on the spread of the block means (EuRoC V1_01 on the ground, motors on: 0.10; taking off: 1.1)
  max_gyro_std_radps: 0.02         # rad/s, > 0: limit on the spread of the gyro's block means (EuRoC at rest 0.006; taking off 0.08)
  accel_bias_prior_mps2: 0.05      # m/s^2, > 0: sigma of the unknown accelerometer bias (it tilts the gravity estimate)
  dynamic_window_s: 1              # s, > 0: --init dynamic (or auto on a moving start) aligns the IMU with the tracks of this first window
  dynamic_min_frames: 8            # integer >= 3: frames the window must have
  dynamic_min_landmarks: 15        # integer >= 1: landmarks seen with parallax it must have
  dynamic_min_observations: 3      # integer >= 2: frames a landmark must be seen in to count
  dynamic_max_residual_deg: 1      # deg, > 0: the alignment is refused above this RMS angular residual (healthy: 0.08; a gyro fault in the window: 4.6)

zupt:                  # the zero-velocity update when the images stand still
  enabled: true                    # true | false
  span_s: 0.25                     # s, > 0: each frame is compared with the newest frame at least this much older
  max_disparity_deg: 0.05          # deg, > 0: still when the median bearing change of the common features is below (EuRoC at rest: 0.003-0.1)
  min_features: 10                 # integer >= 1: common features needed to decide
  sigma_mps: 0.01                  # m/s, > 0: the pseudo-measurement's sigma per axis (the simulated start's speed when first judged moving: 0.017)

inputs:                # what spherebench vio screens out of a recording, and reports
  min_mid_tone_fraction: 0.01      # [0, 1): an image with fewer of its pixels at gray 4-251 is black or saturated, and absent from its frame (0: never)
  gyro_range_radps: 0              # rad/s, >= 0: readings at or beyond it are counted as saturated (0: range unknown, not checked; +-2000 deg/s is 34.9)
  accel_range_mps2: 0              # m/s^2, >= 0: as for the gyro (+-16 g is 156.9)
