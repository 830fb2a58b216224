# The Sphere-VIO paper's coverage comparison: static cross-camera triangulation coverage of four
# rigs at 3 m (spherebench study scenarios/studies/paper_coverage.yaml -o OUT). The rig and
# coverage keys are below, the sequence and estimator keys in multi_vs_stereo.yaml, the ring's in
# camera_count.yaml; study_config.h documents them all.
name: paper_coverage        # letters, digits, '_' and '-': names the study in its outputs

coverage:                   # static triangulation coverage of every rig (camera coverage, per rig)
  depth_m: 3                # m, > 0: the points' distance from the body origin
  pixel_sigma_px: 1         # px, > 0: feature noise, through each camera's own Jacobian (the depth sigma)
  min_parallax_deg: 0.1     # deg, [0, 90): the triangulator's parallax gate (the filter's is 1)

rigs:                       # at least one; each a cell per computation
  - name: seeker_omni4      # unique, letters, digits, '_' and '-': the rig's label and folder
    rig: seeker_omni4       # a preset (spherebench camera list) or a Kalibr camchain, relative to this file
  - name: hilti2022_alphasense
    rig: hilti2022_alphasense
  - name: seeker_stereo     # the paper's "Seeker stereo": the omni rig's front pair
    rig: seeker_omni4
    cameras: [0, 1]         # optional: a subset of the rig's cameras, by index
  - name: tumvi_stereo
    rig: tumvi_stereo
