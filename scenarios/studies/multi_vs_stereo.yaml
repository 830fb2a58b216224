# Four cameras against their stereo subset, as the Sphere-VIO paper compares them (ATE 0.123 vs
# 0.180 m, a ratio of 0.68): seeker_omni4 against its front pair and quad_fisheye_omni against
# its front pair, each on the room, the corridor and the hall with five seeds, with the whole
# pipeline on the images and with the back-end alone on the truth tracks. A subset rig runs the
# estimator on those cameras of its full rig's sequence, so both members of a pair see the same
# images and IMU samples (spherebench study scenarios/studies/multi_vs_stereo.yaml -o OUT).
# Keys as in paper_coverage.yaml, plus the sequence and estimator cells' (study_config.h).
name: multi_vs_stereo

coverage:                   # static coverage of the four rigs beside their ATE
  depth_m: 3
  pixel_sigma_px: 1
  min_parallax_deg: 0.1

rigs:
  - {name: seeker_omni4, rig: seeker_omni4}
  - {name: seeker_stereo, rig: seeker_omni4, cameras: [0, 1]}             # front pair, yaw +-45 deg
  - {name: quad_fisheye_omni, rig: quad_fisheye_omni}
  - {name: quad_front_pair, rig: quad_fisheye_omni, cameras: [0, 1]}      # front pair, yaw +-45 deg

scenarios:                  # each flown by each full rig with each seed (spherebench sim)
  - name: room              # letters, digits, '_' and '-', unique
    file: room.yaml         # a scenario file, relative to this file; its rig and seed are replaced
  - name: corridor
    file: corridor.yaml
  - name: hall
    file: hall.yaml

seeds: [1, 2, 3, 4, 5]      # distinct: the IMU noise and the landmarks of each sequence

variants:                   # the estimator runs compared on every sequence
  - name: hofa              # letters, digits, '_' and '-', unique
    mode: images            # images (spherebench vio) | truth_features (vio --truth-features)
    set: []                 # configuration overrides as vio --set, e.g. [frontend.kind=klt]
  - name: backend           # the filter alone, on the sequences' truth tracks with pixel noise
    mode: truth_features
    pixel_sigma_px: 1       # px >= 0, truth_features only: the tracks' noise (and the filter's sigma)

ratios:                     # ATE(rig) / ATE(baseline) on the same sequences
  - {name: seeker, rig: seeker_omni4, baseline: seeker_stereo}
  - {name: quad, rig: quad_fisheye_omni, baseline: quad_front_pair}
