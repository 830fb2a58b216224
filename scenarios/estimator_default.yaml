# SphereBench estimator configuration: every key at its default (estimator/config/estimator_config.h).
# A missing section or key keeps its default; a present key must be valid; unknown keys are errors.
# Override single keys on the command line with --set section.key=value.

panorama:
  radius_m: 5          # m, > 0: sphere radius = the scene depth the panorama assumes
  fov_h_deg: 360       # deg, (0, 360]: azimuth span of the equirectangular image
  fov_v_deg: 180       # deg, (0, 180]: elevation span
  width_px: 2048       # px, [1, 16384]: panorama width (columns span exactly fov_h_deg)
  height_px: 1024      # px, [1, 16384]: panorama height (rows span exactly fov_v_deg)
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
  cell_px: 32          # px, integer >= 4: side of a square detection grid cell
  max_per_cell: 1      # count, integer >= 1: features kept per grid cell
  border_px: 8         # px, integer >= 0: margin along the image border without detections
