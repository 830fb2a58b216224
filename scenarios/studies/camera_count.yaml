# Camera count: 1 to 6 identical 200-degree equidistant fisheyes at equal yaw spacing on a 5 cm
# ring (spherebench study scenarios/studies/camera_count.yaml -o OUT). Static triangulation
# coverage at 3 m for each count; the ATE and time-per-frame cells of the same rigs are not in
# studies yet.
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
