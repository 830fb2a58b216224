#!/usr/bin/env bash
# The main job on the built-in defaults. Installs what is missing, builds, then runs it.
# Today: the default rig (seeker_omni4: four 210° double-sphere fisheyes) is printed, the default
# scenario (scenarios/seeker_omni4_room.yaml: 20 s in the room) is generated into
# build/demo_sequence/ (EuRoC/ASL layout, Kalibr files, truth), and one of its frames goes through
# the panorama and cross-camera triangulation (build/demo_pano/); with the real EuRoC slice in
# ../shared a real frame does too. Then the estimator (the Sphere-VIO ESKF) runs on the sequence's
# truth landmark tracks with 1 px noise (spherebench vio --truth-features, build/demo_vio/), and
# on the sequence's images through the HOFA front-end (spherebench vio, build/demo_vio_images/),
# and, with ../shared there, on the real EuRoC slice's images (build/demo_vio_euroc/); each prints
# its errors against truth.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/setup.sh"
# The main job needs the program alone: tests and benchmarks are built by the test command.
SB_TARGETS="spherebench" sb_setup
SB="$SB_BUILD/tools/spherebench"
echo
"$SB" camera info seeker_omni4
echo
echo "[demo] rays 2 m away at 0, 60, 100, 106 and 110 deg off cam0's axis -> U V VALID"
echo "       (the image's horizontal edge is 106.8 deg off-axis, so the last one is outside):"
printf '%s\n' "cam0 0 0 2" "cam0 1.7320508 0 1" "cam0 1.9696155 0 -0.3472964" "cam0 1.9225219 0 -0.5512810" \
  "cam0 1.8793852 0 -0.6840403" | "$SB" camera project seeker_omni4

echo
echo "[demo] generating the default sequence (about 20 s on 2 cores):"
rm -rf "$SB_BUILD/demo_sequence"
"$SB" sim "$SB_ROOT/scenarios/seeker_omni4_room.yaml" -o "$SB_BUILD/demo_sequence"
echo
echo "[demo] panorama and cross-camera triangulation of simulated frame 100 (3 s in, moving):"
"$SB" pano "$SB_BUILD/demo_sequence" --frame 100 -o "$SB_BUILD/demo_pano_sim" --set panorama.radius_m=2

EUROC="$SB_ROOT/../shared/data/euroc_v101_micro"
if [ -d "$EUROC" ]; then
  echo
  echo "[demo] panorama and cross-camera triangulation of the first real EuRoC V1_01 frame:"
  "$SB" pano "$EUROC" -o "$SB_BUILD/demo_pano" --set panorama.fov_h_deg=150 --set panorama.fov_v_deg=100 \
    --set panorama.width_px=1200 --set panorama.height_px=800 --set panorama.radius_m=3 2>/dev/null
  echo "[demo] see $SB_BUILD/demo_pano/features.png (features coloured by depth) and features.csv"
fi

echo
echo "[demo] the estimator on the sequence's truth tracks with 1 px noise, against ground truth:"
"$SB" vio "$SB_BUILD/demo_sequence" --truth-features --pixel-sigma 1 --seed 1 -o "$SB_BUILD/demo_vio" --quiet
echo "[demo] see $SB_BUILD/demo_vio/vio.yaml and $SB_BUILD/demo_vio/eval/*.png (trajectory, error, NEES)"

echo
echo "[demo] the whole estimator on the sequence's images (HOFA front-end + ESKF), against ground truth:"
"$SB" vio "$SB_BUILD/demo_sequence" -o "$SB_BUILD/demo_vio_images" --quiet
echo "[demo] see $SB_BUILD/demo_vio_images/vio.yaml, timing.csv and eval/*.png"

if [ -d "$EUROC" ]; then
  echo
  echo "[demo] the whole estimator on the real EuRoC V1_01 slice (4.7 s on the ground, motors running;"
  echo "       four cam1 images are listed but missing, and are counted):"
  "$SB" vio "$EUROC" -o "$SB_BUILD/demo_vio_euroc" --quiet
  echo "[demo] see $SB_BUILD/demo_vio_euroc/vio.yaml, updates.csv and eval/*.png"
fi
