# The truth matrix: rigs nobody tuned the estimator on, drawn by the seeded random rig generator
# (core/rig/random_rig.h; spherebench camera random --seed N prints one), x five scenes x four
# motions (truth_matrix/make_scenarios.py writes the 20 scenario files), one seed: 60 sequences.
# On each: the front-end alone on the truth poses against the rendered depth (track), the whole
# pipeline on the images (hofa), and the back-end alone on the sequence's truth tracks with 1 px
# noise (backend), the reference of hofa's ATE.
#   spherebench study scenarios/studies/truth_matrix.yaml -o OUT
# Each sequence writes its rendered depth for the track cells (about 0.3-2 GB a sequence);
# truth_matrix/run_matrix.sh runs the cells sequence by sequence and frees each sequence's depth
# once its track cell has finished (~20 GB peak instead of ~60 GB).
# Keys as in multi_vs_stereo.yaml (study_config.h).
name: truth_matrix

rigs:                       # seeds chosen so the three rigs hold all eight camera models
  - {name: random21, random: {seed: 21}}   # 6 cameras: pinhole, ds, omni-radtan x2, eucm, equi
  - {name: random8, random: {seed: 8}}     # 4 cameras: ds, fov, equi, omni
  - {name: random7, random: {seed: 7}}     # 1 camera: pinhole-radtan (monocular)

scenarios:
  - {name: room_walk, file: truth_matrix/room_walk.yaml}
  - {name: room_fast, file: truth_matrix/room_fast.yaml}
  - {name: room_rotate, file: truth_matrix/room_rotate.yaml}
  - {name: room_hover, file: truth_matrix/room_hover.yaml}
  - {name: corridor_walk, file: truth_matrix/corridor_walk.yaml}
  - {name: corridor_fast, file: truth_matrix/corridor_fast.yaml}
  - {name: corridor_rotate, file: truth_matrix/corridor_rotate.yaml}
  - {name: corridor_hover, file: truth_matrix/corridor_hover.yaml}
  - {name: hall_walk, file: truth_matrix/hall_walk.yaml}
  - {name: hall_fast, file: truth_matrix/hall_fast.yaml}
  - {name: hall_rotate, file: truth_matrix/hall_rotate.yaml}
  - {name: hall_hover, file: truth_matrix/hall_hover.yaml}
  - {name: tiles_walk, file: truth_matrix/tiles_walk.yaml}
  - {name: tiles_fast, file: truth_matrix/tiles_fast.yaml}
  - {name: tiles_rotate, file: truth_matrix/tiles_rotate.yaml}
  - {name: tiles_hover, file: truth_matrix/tiles_hover.yaml}
  - {name: plain_walk, file: truth_matrix/plain_walk.yaml}
  - {name: plain_fast, file: truth_matrix/plain_fast.yaml}
  - {name: plain_rotate, file: truth_matrix/plain_rotate.yaml}
  - {name: plain_hover, file: truth_matrix/plain_hover.yaml}

seeds: [1]

variants:
  - name: track             # spherebench track --poses truth: the front-end against the rendered depth
    mode: track
  - name: hofa              # spherebench vio on the images
    mode: images
  - name: backend           # vio --truth-features with 1 px noise: the reference ATE
    mode: truth_features
    pixel_sigma_px: 1
