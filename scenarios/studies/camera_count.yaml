# Camera count: 1 to 6 identical 200-degree equidistant fisheyes at equal yaw spacing on a 5 cm
# ring (spherebench study scenarios/studies/camera_count.yaml -o OUT): static triangulation
# coverage at 3 m, and the ATE and time per frame of the estimator in the room, against the
# number of cameras (cf. Kaveti et al. 2023 on camera count and overlap in multi-camera SLAM).
name: camera_count

coverage:
  depth_m: 3
  pixel_sigma_px: 1
  min_parallax_deg: 0.1

rigs:                       # ring: core/rig/ring_rig.h; yaw_spacing_deg defaults to 360 / cameras
  - {name: ring1, ring: {cameras: 1, fov_deg: 200, radius_m: 0.05}}
  - {name: ring2, ring: {cameras: 2, fov_deg: 200, radius_m: 0.05}}
  - {name: ring3, ring: {cameras: 3, fov_deg: 200, radius_m: 0.05}}
  - {name: ring4, ring: {cameras: 4, fov_deg: 200, radius_m: 0.05}}
  - {name: ring5, ring: {cameras: 5, fov_deg: 200, radius_m: 0.05}}
  - {name: ring6, ring: {cameras: 6, fov_deg: 200, radius_m: 0.05}}

scenarios:
  - {name: room, file: room.yaml}

seeds: [1, 2]

variants:
  - {name: hofa, mode: images}
  - {name: backend, mode: truth_features}
