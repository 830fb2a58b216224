#!/usr/bin/env python3
"""Generate the Kalibr-format rig presets under rigs/NAME/.

For every preset NAME this writes
  rigs/NAME/camchain-imucam.yaml   Kalibr camchain-imucam (cam0, cam1, ...)
  rigs/NAME/imu.yaml               Kalibr imu.yaml (noise densities, rate, topic)

Usage:
  python3 rigs/make_presets.py            write all presets, then run the checks
  python3 rigs/make_presets.py --check    only check the files on disk (no writing)

Standard library only (PyYAML is used for an extra cross-check when it is
installed; a minimal parser for the subset written here is always used).

Sources: shared/reference/calibrations.md (real calibrations; numbers copied
digit for digit, only the Unicode minus replaced by '-') and
shared/design/cameras.md section 3 (format conventions).

Conventions (Kalibr):
  * body frame = IMU frame;
  * T_cam_imu maps IMU coordinates into the camera: p_cam = T_cam_imu * p_imu;
  * T_cn_cnm1 (cam1 onward) maps cam n-1 into cam n:
        T_cn_cnm1 = T_cam_imu[n] * T_imu_cam[n-1]
    where T_imu_cam[n-1] is the inverse of T_cam_imu[n-1] (the source matrix
    itself where the source gives T_imu_cam, else the rigid inverse);
  * timeshift_cam_imu in seconds, t_imu = t_cam + shift;
  * 4x4 matrices are lists of 4 row lists;
  * every float is written with repr() (shortest round-trip form), with ".0"
    inserted into exponent forms without a dot (repr gives "1e-05"; YAML 1.1 /
    PyYAML, which Kalibr uses, reads that as a string, "1.0e-05" as a float).
"""

import math
import os
import re
import sys

HERE = os.path.dirname(os.path.abspath(__file__))

# ---------------------------------------------------------------------------
# Source numbers (shared/reference/calibrations.md), copied digit for digit.
# ---------------------------------------------------------------------------

# EuRoC mav0/camN/sensor.yaml. T_BS maps sensor to body (= IMU): T_BS = T_imu_cam.
EUROC = [
    dict(
        intrinsics=[458.654, 457.296, 367.215, 248.375],  # fu fv cu cv
        distortion=[-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05],  # k1 k2 p1 p2
        T_BS=[[0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975],
              [0.999557249008, 0.0149672133247, 0.025715529948, -0.064676986768],
              [-0.0257744366974, 0.00375618835797, 0.999660727178, 0.00981073058949],
              [0.0, 0.0, 0.0, 1.0]],
    ),
    dict(
        intrinsics=[457.587, 456.134, 379.999, 255.238],
        distortion=[-0.28368365, 0.07451284, -0.00010473, -3.55590700e-05],
        T_BS=[[0.0125552670891, -0.999755099723, 0.0182237714554, -0.0198435579556],
              [0.999598781151, 0.0130119051815, 0.0251588363115, 0.0453689425024],
              [-0.0253898008918, 0.0179005838253, 0.999517347078, 0.00786212447038],
              [0.0, 0.0, 0.0, 1.0]],
    ),
]
EUROC_RESOLUTION = [752, 480]

# TUM-VI 512x512, OpenVINS config/tum_vi/kalibr_imucam_chain.yaml (pinhole-equi).
# The rows given are the top three rows of T_cam_imu.
TUMVI = [
    dict(
        intrinsics=[190.97847715128717, 190.9733070521226, 254.93170605935475, 256.8974428996504],
        distortion=[0.0034823894022493434, 0.0007150348452162257, -0.0020532361418706202,
                    0.00020293673591811182],
        T_cam_imu_rows=[[-0.9995250378696743, 0.029615343885863205, -0.008522328211654736, 0.04727988224914392],
                        [0.0075019185074052044, -0.03439736061393144, -0.9993800792498829, -0.047443232143367084],
                        [-0.02989013031643309, -0.998969345370175, 0.03415885127385616, -0.0681999605066297]],
    ),
    dict(
        intrinsics=[190.44236969414825, 190.4344384721956, 252.59949716835982, 254.91723064636983],
        distortion=[0.0034003170790442797, 0.001766278153469831, -0.00266312569781606,
                    0.0003299517423931039],
        T_cam_imu_rows=[[-0.9995110484978581, 0.030299116376600627, -0.0077218830287333565, -0.053697434688869734],
                        [0.008104079263822521, 0.012511643720192351, -0.9998888851620987, -0.046131737923635924],
                        [-0.030199136245891378, -0.9994625667418545, -0.012751072573940885, -0.07149261284195751]],
    ),
]
TUMVI_RESOLUTION = [512, 512]

# TUM-VI Basalt DS refit, cam0 (data/tumvi_512_ds_calib.json), Basalt order fx fy cx cy xi alpha.
TUMVI_DS_CAM0_BASALT = [158.28600034966977, 158.2743455478755, 254.96116578191653, 256.8894394501779,
                        -0.17213086034353243, 0.5931177593944744]

# HILTI 2022 Alphasense (swift_vio-derived config_hiltislam2022_mincalib.yaml; T_SC = T_imu_cam).
HILTI = [
    dict(
        intrinsics=[351.31400364193297, 351.4911744656785, 367.8522793375995, 253.8402144980996],
        distortion=[-0.03696737352869157, -0.008917880497032812, 0.008912969593422046, -0.0037685977496087313],
        t_imu_cam=[0.05126355, 0.045390122, -0.013214913],
        R_imu_cam=[[0.006708021, 0.002425644, 0.999974559],
                   [0.99992642, 0.010091197, -0.006732177],
                   [-0.01010727, 0.999946141, -0.002357773]],
        timeshift=0.0019071204237431304,
        axis=(1, 0, 0),  # +x (table column "optical axis in IMU")
    ),
    dict(
        intrinsics=[352.6489794433894, 352.8586498571586, 347.8170010310082, 270.5806692485468],
        distortion=[-0.039086652082708805, -0.005525347047415151, 0.004398151558986798, -0.0019701263170917808],
        t_imu_cam=[0.050392018, -0.062783167, -0.013143268],
        R_imu_cam=[[0.001655613, 0.000935009, 0.999998192],
                   [0.999984064, 0.005395691, -0.001660634],
                   [-0.005397234, 0.999985006, -0.000926061]],
        timeshift=0.001901867458041627,
        axis=(1, 0, 0),  # +x
    ),
    dict(
        intrinsics=[350.70040966794545, 350.8792449525716, 375.2977403521422, 268.5927747079796],
        distortion=[-0.041202246303621064, -0.0012607385825244833, 0.0006712169937177444, -0.0006234254968089226],
        t_imu_cam=[0.006841138, -0.007996774, -0.034113804],
        R_imu_cam=[[0.999989755, 0.004238471, -0.001588954],
                   [0.004234052, -0.999987188, -0.002774217],
                   [-0.001600692, 0.002767461, -0.999994889]],
        timeshift=0.001939579925335353,
        axis=(0, 0, -1),  # -z
    ),
    dict(
        intrinsics=[352.9514843860555, 353.32837903547403, 363.93345228274336, 266.14511705007413],
        distortion=[-0.03890973498616883, -0.002604676547864069, 0.0004634700730293949, -0.00036698216675371063],
        t_imu_cam=[-0.002741699, 0.057230165, -0.011011484],
        R_imu_cam=[[-0.999891689, 0.01270714, 0.007425498],
                   [0.007396042, -0.002363531, 0.999969856],
                   [0.012724308, 0.999916468, 0.002269292]],
        timeshift=0.0018128742099424312,
        axis=(0, 1, 0),  # +y
    ),
    dict(
        intrinsics=[351.5132148653381, 351.7557554938886, 342.8425988673232, 259.91793254535776],
        distortion=[-0.03842764034005408, -0.005841411460411122, 0.003451041303088915, -0.0011463543672005018],
        t_imu_cam=[-0.006567639, -0.074837542, -0.016833275],
        R_imu_cam=[[0.99998804, 0.004797009, -0.000952925],
                   [-0.000942428, -0.00219009, -0.999997158],
                   [-0.004799082, 0.999986096, -0.002185543]],
        timeshift=0.0017123033924705262,
        axis=(0, -1, 0),  # -y
    ),
]
HILTI_RESOLUTION = [720, 540]

# D2SLAM/OmniNxt config/quadcam_drone_0/fisheye_cams.yaml: omni [xi fu fv pu pv] + radtan [k1 k2 p1 p2].
D2SLAM = [
    dict(intrinsics=[2.0049454939611144, 1100.7576209311985, 1100.7553892778865, 633.4406713878041, 385.55567241428605],
         distortion=[-0.23329725249619607, 0.33143720745911415, 0.0006446556832693709, -0.000943259726244044]),
    dict(intrinsics=[2.0436956730886595, 1115.043213832541, 1115.5513341372236, 645.7652869527604, 375.84850075305417],
         distortion=[-0.22393910952463467, 0.408003965557457, -7.560142757879889e-05, -0.00017112432791507146]),
    dict(intrinsics=[1.9061741126367198, 1067.548228161144, 1067.6771295849874, 646.6116098182167, 364.7174605462046],
         distortion=[-0.23479730857757508, 0.192134977639519, -7.77260515936517e-05, -0.0004935439712459048]),
    dict(intrinsics=[2.1284399844124504, 1151.2122310472582, 1151.3187312413327, 653.7551647113282, 342.6744014746011],
         distortion=[-0.20765618738522187, 0.5518464298957714, -0.0007304937345228117, 0.00034838786831104955]),
]
D2SLAM_RESOLUTION = [1280, 720]

# Basalt data/t265_kb4_calib.json cam0: fx fy cx cy k1 k2 k3 k4 (848x800).
T265_CAM0 = [286.60144163375528, 286.4617087423328, 422.2765876951761, 395.2246466040553,
             -0.006762412326815424, 0.045170283325720008, -0.043515167278210638, 0.008374959821591333]
T265_RESOLUTION = [848, 800]

# IMU noise (Kalibr continuous-time densities).
IMU_EUROC = dict(  # ADIS16448, as commonly used for EuRoC
    accelerometer_noise_density=2.0e-3,
    accelerometer_random_walk=3.0e-3,
    gyroscope_noise_density=1.6968e-4,
    gyroscope_random_walk=1.9393e-5,
    update_rate=200.0,
)
IMU_TUMVI = dict(  # BMI160
    accelerometer_noise_density=0.0028,
    accelerometer_random_walk=0.00086,
    gyroscope_noise_density=0.00016,
    gyroscope_random_walk=2.2e-5,
    update_rate=200.0,
)

# ---------------------------------------------------------------------------
# Small linear algebra on lists (4x4 homogeneous, 3x3 rotations).
# ---------------------------------------------------------------------------


def clean(x):
    """float, with -0.0 turned into 0.0."""
    x = float(x)
    return 0.0 if x == 0.0 else x


def dot(a, b):
    return math.fsum(x * y for x, y in zip(a, b))


def cross(a, b):
    return [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]


def norm(a):
    return math.sqrt(dot(a, a))


def sub(a, b):
    return [x - y for x, y in zip(a, b)]


def matmul(A, B):
    n, m, p = len(A), len(B), len(B[0])
    return [[clean(math.fsum(A[i][k] * B[k][j] for k in range(m))) for j in range(p)] for i in range(n)]


def rot(T):
    return [row[:3] for row in T[:3]]


def trans(T):
    return [T[i][3] for i in range(3)]


def make_T(R, t):
    return [[clean(R[i][0]), clean(R[i][1]), clean(R[i][2]), clean(t[i])] for i in range(3)] + \
        [[0.0, 0.0, 0.0, 1.0]]


def rigid_inverse(T):
    """[R t; 0 1]^-1 taken as [R^T, -R^T t] (no re-orthonormalization)."""
    R, t = rot(T), trans(T)
    Rt = [[R[j][i] for j in range(3)] for i in range(3)]
    ti = [-math.fsum(Rt[i][k] * t[k] for k in range(3)) for i in range(3)]
    return make_T(Rt, ti)


def orthonormality_error(R):
    """max |R^T R - I| and |det R - 1|."""
    err = 0.0
    for a in range(3):
        for b in range(3):
            s = math.fsum(R[i][a] * R[i][b] for i in range(3))
            err = max(err, abs(s - (1.0 if a == b else 0.0)))
    det = dot(R[0], cross(R[1], R[2]))
    return max(err, abs(det - 1.0))


def snap(v):
    """Snap trig values that are exact in degrees: 0, +-1, +-sqrt(1/2)."""
    for exact in (0.0, 1.0, -1.0, math.sqrt(0.5), -math.sqrt(0.5)):
        if abs(v - exact) < 1e-15:
            return exact
    return v


def designed_T_imu_cam(yaw_deg, centre):
    """Camera with a horizontal optical axis at yaw psi (about body +z from +x
    towards +y), camera y = body down, camera x = y x z; centre in body frame."""
    psi = math.radians(yaw_deg)
    z_cam = [snap(math.cos(psi)), snap(math.sin(psi)), 0.0]
    y_cam = [0.0, 0.0, -1.0]
    x_cam = [clean(snap(v)) for v in cross(y_cam, z_cam)]
    R = [[x_cam[i], y_cam[i], z_cam[i]] for i in range(3)]  # columns x, y, z
    return make_T(R, centre)


# ---------------------------------------------------------------------------
# Presets
# ---------------------------------------------------------------------------


def camera(model, intrinsics, dist_model, dist, resolution, T_cam_imu, T_imu_cam, timeshift,
           overlaps, topic):
    return dict(camera_model=model, intrinsics=[float(v) for v in intrinsics],
                distortion_model=dist_model, distortion_coeffs=[float(v) for v in dist],
                resolution=list(resolution), T_cam_imu=T_cam_imu, T_imu_cam=T_imu_cam,
                timeshift_cam_imu=float(timeshift), cam_overlaps=list(overlaps), rostopic=topic)


def ring_overlaps(n):
    return [sorted({(k - 1) % n, (k + 1) % n}) for k in range(n)]


def preset_euroc():
    cams = []
    for k, c in enumerate(EUROC):
        T_imu_cam = [list(map(float, r)) for r in c["T_BS"]]
        cams.append(camera("pinhole", c["intrinsics"], "radtan", c["distortion"], EUROC_RESOLUTION,
                           rigid_inverse(T_imu_cam), T_imu_cam, 0.0, [1 - k], "/cam%d/image_raw" % k))
    header = [
        "Preset euroc_stereo: EuRoC MAV stereo pair (real calibration).",
        "Source: EuRoC MAV mav0/cam0/sensor.yaml and mav0/cam1/sensor.yaml, as carried in",
        "shared/reference/calibrations.md. intrinsics [fu fv cu cv], radial-tangential [k1 k2 p1 p2].",
        "T_cam_imu = inverse of T_BS (rigid inverse R^T, -R^T t of the T_BS rows as given;",
        "not re-orthonormalized). T_cn_cnm1 = T_cam_imu[1] * T_BS[0].",
        "Body frame = IMU frame (imu0 T_BS = I). timeshift_cam_imu: none published, 0.0.",
    ]
    imu_header = ["Preset euroc_stereo: EuRoC MAV IMU (ADIS16448), Kalibr noise densities as commonly used",
                  "for EuRoC (shared/reference/calibrations.md, 'IMU noise'). 200 Hz."]
    return dict(cams=cams, header=header, imu=IMU_EUROC, imu_topic="/imu0", imu_header=imu_header)


def preset_tumvi():
    cams = []
    for k, c in enumerate(TUMVI):
        T_cam_imu = [list(map(float, r)) for r in c["T_cam_imu_rows"]] + [[0.0, 0.0, 0.0, 1.0]]
        cams.append(camera("pinhole", c["intrinsics"], "equidistant", c["distortion"], TUMVI_RESOLUTION,
                           T_cam_imu, rigid_inverse(T_cam_imu), 0.0, [1 - k], "/cam%d/image_raw" % k))
    header = [
        "Preset tumvi_stereo: TUM-VI 512x512 stereo pair (real calibration), pinhole-equi (KB4).",
        "Source: OpenVINS config/tum_vi/kalibr_imucam_chain.yaml, as carried in",
        "shared/reference/calibrations.md. T_cam_imu rows copied as given (top 3 rows, [0,0,0,1]",
        "appended). T_cn_cnm1 = T_cam_imu[1] * rigid_inverse(T_cam_imu[0]).",
        "timeshift_cam_imu: not in the reference, set to 0.0. Body frame = IMU frame.",
    ]
    imu_header = ["Preset tumvi_stereo: TUM-VI IMU (Bosch BMI160), Kalibr noise densities from",
                  "shared/reference/calibrations.md ('IMU noise'). 200 Hz."]
    return dict(cams=cams, header=header, imu=IMU_TUMVI, imu_topic="/imu0", imu_header=imu_header)


def preset_hilti():
    cams = []
    for k, c in enumerate(HILTI):
        T_imu_cam = make_T(c["R_imu_cam"], c["t_imu_cam"])
        overlaps = [1 - k] if k < 2 else []
        cams.append(camera("pinhole", c["intrinsics"], "equidistant", c["distortion"], HILTI_RESOLUTION,
                           rigid_inverse(T_imu_cam), T_imu_cam, c["timeshift"], overlaps,
                           "/alphasense/cam%d/image_raw" % k))
    header = [
        "Preset hilti2022_alphasense: HILTI 2022 Alphasense, 5 x 720x540 pinhole-equi (real calibration).",
        "Source: swift_vio-derived sliding_window_estimator/config/hiltislam/",
        "config_hiltislam2022_mincalib.yaml (repo yiichu03/vio_imu_process), as carried in",
        "shared/reference/calibrations.md. Its T_SC is T_imu_cam; T_cam_imu = rigid inverse of it",
        "(R^T, -R^T t; not re-orthonormalized). Optical axes in IMU: cam0 +x, cam1 +x, cam2 -z,",
        "cam3 +y, cam4 -y. timeshift_cam_imu from the same table. cam_overlaps: front stereo",
        "cam0<->cam1 only. Body frame = IMU frame.",
    ]
    imu_header = [
        "Preset hilti2022_alphasense: IMU noise NOT from the HILTI calibration: the reference has no",
        "Alphasense IMU noise, so these are the TUM-VI Bosch BMI160 densities (both are Bosch",
        "consumer MEMS IMUs), shared/reference/calibrations.md ('IMU noise'). 200 Hz (imu_rate of",
        "the swift_vio config, unverified against the dataset).",
    ]
    return dict(cams=cams, header=header, imu=IMU_TUMVI, imu_topic="/alphasense/imu", imu_header=imu_header)


EUROC_IMU_DESIGN_HEADER = ["IMU noise: EuRoC ADIS16448 densities as commonly used (shared/reference/",
                           "calibrations.md, 'IMU noise'), 200 Hz; chosen for the design, not calibrated."]

QUAD_YAWS = [45.0, -45.0, -135.0, 135.0]
QUAD_RADIUS = 0.06


def preset_quad():
    cams = []
    overlaps = ring_overlaps(4)
    for k, c in enumerate(D2SLAM):
        psi = math.radians(QUAD_YAWS[k])
        centre = [QUAD_RADIUS * snap(math.cos(psi)), QUAD_RADIUS * snap(math.sin(psi)), 0.0]
        T_imu_cam = designed_T_imu_cam(QUAD_YAWS[k], centre)
        cams.append(camera("omni", c["intrinsics"], "radtan", c["distortion"], D2SLAM_RESOLUTION,
                           rigid_inverse(T_imu_cam), T_imu_cam, 0.0, overlaps[k], "/cam%d/image_raw" % k))
    header = [
        "Preset quad_fisheye_omni: four omni-radtan (Mei) fisheyes on a ring.",
        "Intrinsics (real calibration): D2SLAM/OmniNxt config/quadcam_drone_0/fisheye_cams.yaml,",
        "as carried in shared/reference/calibrations.md; omni [xi fu fv pu pv], radtan [k1 k2 p1 p2].",
        "Extrinsics: DESIGNED, NOT CALIBRATED (the source's per-camera extrinsics are not reproduced).",
        "Body x forward, y left, z up; camera z = optical axis, x right, y down (= body -z).",
        "Yaw (about body +z from +x towards +y): cam0 +45, cam1 -45, cam2 -135, cam3 +135 deg;",
        "centres on a horizontal ring of radius 0.06 m at the camera's yaw, height 0.",
        "timeshift_cam_imu 0.0 (design). Body frame = IMU frame.",
    ]
    imu_header = ["Preset quad_fisheye_omni (design)."] + EUROC_IMU_DESIGN_HEADER
    return dict(cams=cams, header=header, imu=IMU_EUROC, imu_topic="/imu0", imu_header=imu_header)


SEEKER_YAWS = [0.0, -90.0, 180.0, 90.0]
SEEKER_CENTRE_DIST = 0.025 * math.sqrt(2.0)
SEEKER_INTRINSICS = [-0.2, 0.6, 150.0, 150.0, 319.5, 239.5]  # xi alpha fu fv pu pv


def preset_seeker():
    cams = []
    overlaps = ring_overlaps(4)
    for k in range(4):
        psi = math.radians(SEEKER_YAWS[k])
        centre = [SEEKER_CENTRE_DIST * snap(math.cos(psi)), SEEKER_CENTRE_DIST * snap(math.sin(psi)), 0.0]
        T_imu_cam = designed_T_imu_cam(SEEKER_YAWS[k], centre)
        cams.append(camera("ds", SEEKER_INTRINSICS, "none", [], [640, 480],
                           rigid_inverse(T_imu_cam), T_imu_cam, 0.0, overlaps[k], "/cam%d/image_raw" % k))
    header = [
        "Preset seeker_omni4: DESIGNED, NOT CALIBRATED. Models the Sphere-VIO paper's Seeker OMNI-D",
        "rig (four 206+ deg fisheyes, 360 deg horizontal coverage, 5 cm baseline between",
        "neighbours); no public calibration exists.",
        "4 x double sphere (ds-none), 640x480, [xi alpha fu fv pu pv] = [-0.2, 0.6, 150, 150, 319.5, 239.5]:",
        "~105 deg off-axis at ~316 px from the centre (~210 deg horizontal FOV); DS validity limit ~122 deg.",
        "Body x forward, y left, z up; camera z = optical axis, x right, y down (= body -z).",
        "Yaw: cam0 0 (front), cam1 -90 (right), cam2 180 (back), cam3 +90 (left) deg; each centre",
        "0.025*sqrt(2) m from the body origin along its own axis (neighbours 0.05 m apart), height 0.",
        "timeshift_cam_imu 0.0 (design). Body frame = IMU frame.",
    ]
    imu_header = ["Preset seeker_omni4 (design; the paper's rig has an industrial IMU, no published noise)."] \
        + EUROC_IMU_DESIGN_HEADER
    return dict(cams=cams, header=header, imu=IMU_EUROC, imu_topic="/imu0", imu_header=imu_header)


def preset_hetero():
    cams = []
    front = [500.0, 500.0, 319.5, 239.5]
    for k, centre in enumerate([[0.05, 0.05, 0.0], [0.05, -0.05, 0.0]]):
        T = designed_T_imu_cam(0.0, centre)
        cams.append(camera("pinhole", front, "none", [], [640, 480], rigid_inverse(T), T, 0.0, [1 - k],
                           "/cam%d/image_raw" % k))
    T = designed_T_imu_cam(90.0, [0.0, 0.06, 0.0])
    cams.append(camera("pinhole", T265_CAM0[:4], "equidistant", T265_CAM0[4:], T265_RESOLUTION,
                       rigid_inverse(T), T, 0.0, [], "/cam2/image_raw"))
    fx, fy, cx, cy, xi, alpha = TUMVI_DS_CAM0_BASALT
    T = designed_T_imu_cam(180.0, [-0.06, 0.0, 0.0])
    cams.append(camera("ds", [xi, alpha, fx, fy, cx, cy], "none", [], TUMVI_RESOLUTION,
                       rigid_inverse(T), T, 0.0, [], "/cam3/image_raw"))
    header = [
        "Preset hetero_mix: heterogeneous rig. Extrinsics DESIGNED, NOT CALIBRATED.",
        "Body x forward, y left, z up; camera z = optical axis, x right, y down (= body -z).",
        "cam0/cam1: designed front stereo pair, pinhole, no distortion, 640x480, f 500, c (319.5, 239.5)",
        "  (~65 deg HFOV), looking along body +x, centres (0.05, +0.05, 0) left and (0.05, -0.05, 0) right.",
        "cam2: left KB4 camera, yaw +90 deg, centre (0, 0.06, 0); intrinsics = RealSense T265 cam0,",
        "  Basalt data/t265_kb4_calib.json (848x800, fx fy cx cy, k1..k4).",
        "cam3: rear double sphere, yaw 180 deg, centre (-0.06, 0, 0); intrinsics = TUM-VI 512 DS cam0",
        "  Basalt refit data/tumvi_512_ds_calib.json, Basalt order fx fy cx cy xi alpha converted",
        "  to Kalibr [xi alpha fu fv pu pv].",
        "Intrinsics numbers from shared/reference/calibrations.md. timeshift_cam_imu 0.0 (design).",
        "Body frame = IMU frame.",
    ]
    imu_header = ["Preset hetero_mix (design)."] + EUROC_IMU_DESIGN_HEADER
    return dict(cams=cams, header=header, imu=IMU_EUROC, imu_topic="/imu0", imu_header=imu_header)


def preset_updown():
    cams = []
    fx, fy, cx, cy, xi, alpha = TUMVI_DS_CAM0_BASALT
    T = designed_T_imu_cam(0.0, [0.05, 0.0, 0.0])
    cams.append(camera("ds", [xi, alpha, fx, fy, cx, cy], "none", [], TUMVI_RESOLUTION,
                       rigid_inverse(T), T, 0.0, [1, 2], "/cam0/image_raw"))
    # Straight up: optical axis body +z, camera x = body -y, camera y = body +x.
    T = make_T([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]], [0.0, 0.0, 0.04])
    cams.append(camera("pinhole", T265_CAM0[:4], "equidistant", T265_CAM0[4:], T265_RESOLUTION,
                       rigid_inverse(T), T, 0.0, [0], "/cam1/image_raw"))
    # Straight down: optical axis body -z, camera x = body -y, camera y = body -x.
    T = make_T([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]], [0.0, 0.0, -0.04])
    cams.append(camera("pinhole", [400.0, 400.0, 319.5, 239.5], "radtan", [-0.05, 0.01, 0.0005, -0.0003],
                       [640, 480], rigid_inverse(T), T, 0.0, [0], "/cam2/image_raw"))
    header = [
        "Preset updown_mix: cameras looking straight up and straight down. Extrinsics DESIGNED, NOT",
        "CALIBRATED. Body x forward, y left, z up; camera z = optical axis.",
        "cam0: front double sphere, yaw 0, centre (0.05, 0, 0); intrinsics = TUM-VI 512 DS cam0",
        "  (Basalt refit, Kalibr order [xi alpha fu fv pu pv]).",
        "cam1: KB4 looking straight up (optical axis body +z, x = body -y), centre (0, 0, 0.04);",
        "  intrinsics = RealSense T265 cam0 (848x800, k1..k4).",
        "cam2: pinhole radial-tangential looking straight down (optical axis body -z, x = body -y),",
        "  centre (0, 0, -0.04); designed f 400 (78.9 deg HFOV), k1 -0.05 k2 0.01 p1 5e-4 p2 -3e-4.",
        "Intrinsics numbers from shared/reference/calibrations.md except cam2's. timeshift 0.0 (design).",
        "Body frame = IMU frame.",
    ]
    imu_header = ["Preset updown_mix (design)."] + EUROC_IMU_DESIGN_HEADER
    return dict(cams=cams, header=header, imu=IMU_EUROC, imu_topic="/imu0", imu_header=imu_header)


PRESETS = [
    ("euroc_stereo", preset_euroc),
    ("tumvi_stereo", preset_tumvi),
    ("hilti2022_alphasense", preset_hilti),
    ("quad_fisheye_omni", preset_quad),
    ("seeker_omni4", preset_seeker),
    ("hetero_mix", preset_hetero),
    ("updown_mix", preset_updown),
]


DESIGNED = {"quad_fisheye_omni", "seeker_omni4", "hetero_mix", "updown_mix"}


def finish(name, p):
    """Add T_cn_cnm1 = T_cam_imu[n] * T_imu_cam[n-1]. For designed rigs, entries within 1e-15 of
    0 or +-1 are snapped (e.g. sqrt(1/2)^2 + sqrt(1/2)^2 = 1.0000000000000002 -> 1.0)."""
    for n in range(1, len(p["cams"])):
        T = matmul(p["cams"][n]["T_cam_imu"], p["cams"][n - 1]["T_imu_cam"])
        if name in DESIGNED:
            T = [[clean(snap(v)) if abs(abs(v) - 1.0) < 1e-15 or abs(v) < 1e-15 else v for v in row]
                 for row in T]
        p["cams"][n]["T_cn_cnm1"] = T
    return p


# ---------------------------------------------------------------------------
# Writing
# ---------------------------------------------------------------------------


def fmt_float(x):
    x = clean(x)
    if math.isinf(x) or math.isnan(x):
        raise ValueError("non-finite value")
    s = repr(x)
    if "e" in s:
        mant, exp = s.split("e")
        if "." not in mant:
            mant += ".0"
        s = mant + "e" + exp
    assert float(s) == x
    return s


def fmt_list(v, as_int=False):
    return "[" + ", ".join(str(int(x)) if as_int else fmt_float(x) for x in v) + "]"


def fmt_matrix(T, indent):
    return "".join("%s- %s\n" % (indent, fmt_list(row)) for row in T)


CAM_KEYS = ["camera_model", "intrinsics", "distortion_model", "distortion_coeffs", "resolution",
            "T_cam_imu", "T_cn_cnm1", "timeshift_cam_imu", "cam_overlaps", "rostopic"]


def camchain_text(name, p):
    out = ["# %s\n" % h for h in p["header"]]
    out.append("# Generated by rigs/make_presets.py; edit the script, not this file.\n")
    for k, c in enumerate(p["cams"]):
        out.append("cam%d:\n" % k)
        out.append("  camera_model: %s\n" % c["camera_model"])
        out.append("  intrinsics: %s\n" % fmt_list(c["intrinsics"]))
        out.append("  distortion_model: %s\n" % c["distortion_model"])
        out.append("  distortion_coeffs: %s\n" % fmt_list(c["distortion_coeffs"]))
        out.append("  resolution: %s\n" % fmt_list(c["resolution"], as_int=True))
        out.append("  T_cam_imu:\n" + fmt_matrix(c["T_cam_imu"], "  "))
        if k > 0:
            out.append("  T_cn_cnm1:\n" + fmt_matrix(c["T_cn_cnm1"], "  "))
        out.append("  timeshift_cam_imu: %s\n" % fmt_float(c["timeshift_cam_imu"]))
        out.append("  cam_overlaps: %s\n" % fmt_list(c["cam_overlaps"], as_int=True))
        out.append("  rostopic: %s\n" % c["rostopic"])
    return "".join(out)


IMU_KEYS = ["accelerometer_noise_density", "accelerometer_random_walk", "gyroscope_noise_density",
            "gyroscope_random_walk"]


def imu_text(name, p):
    out = ["# %s\n" % h for h in p["imu_header"]]
    out.append("# Units: accel m/s^2/sqrt(Hz), accel walk m/s^3/sqrt(Hz), gyro rad/s/sqrt(Hz),\n")
    out.append("# gyro walk rad/s^2/sqrt(Hz), update_rate Hz.\n")
    out.append("# Generated by rigs/make_presets.py; edit the script, not this file.\n")
    for key in IMU_KEYS:
        out.append("%s: %s\n" % (key, fmt_float(p["imu"][key])))
    out.append("rostopic: %s\n" % p["imu_topic"])
    out.append("update_rate: %s\n" % fmt_float(p["imu"]["update_rate"]))
    return "".join(out)


def build_all():
    return [(name, finish(name, fn())) for name, fn in PRESETS]


def write_all(presets):
    written = []
    for name, p in presets:
        d = os.path.join(HERE, name)
        os.makedirs(d, exist_ok=True)
        for fname, text in (("camchain-imucam.yaml", camchain_text(name, p)), ("imu.yaml", imu_text(name, p))):
            path = os.path.join(d, fname)
            with open(path, "w") as f:
                f.write(text)
            written.append(os.path.relpath(path, os.path.dirname(HERE)))
    return written


# ---------------------------------------------------------------------------
# Checking
# ---------------------------------------------------------------------------

_INT = re.compile(r"^[-+]?[0-9]+$")
_FLOAT = re.compile(r"^[-+]?[0-9]+\.[0-9]*(?:[eE][-+]?[0-9]+)?$")


def _scalar(s):
    s = s.strip()
    if _INT.match(s):
        return int(s)
    if _FLOAT.match(s):
        return float(s)
    return s


def _value(s):
    s = s.strip()
    if s.startswith("["):
        assert s.endswith("]"), s
        body = s[1:-1].strip()
        return [_scalar(x) for x in body.split(",")] if body else []
    return _scalar(s)


def mini_parse(text):
    """Minimal parser for exactly the YAML subset written above."""
    root, cur, cur_key = {}, None, None
    for line in text.splitlines():
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        if not line.startswith(" "):
            key, _, rest = line.partition(":")
            if rest.strip():
                root[key] = _value(rest)
                cur = None
            else:
                cur = root[key] = {}
        elif line.startswith("  - "):
            cur[cur_key].append(_value(line[4:]))
        elif line.startswith("  ") and not line.startswith("   "):
            key, _, rest = line.strip().partition(":")
            cur_key = key
            cur[key] = _value(rest) if rest.strip() else []
        else:
            raise ValueError("unexpected line: %r" % line)
    return root


def same(a, b):
    """Exact structural equality, treating int/float alike only where values are equal."""
    if isinstance(a, dict):
        return isinstance(b, dict) and set(a) == set(b) and all(same(a[k], b[k]) for k in a)
    if isinstance(a, list):
        return isinstance(b, list) and len(a) == len(b) and all(same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        return isinstance(a, float) and isinstance(b, float) and a == b
    return a == b


def expected_dict(p):
    d = {}
    for k, c in enumerate(p["cams"]):
        e = {key: c[key] for key in CAM_KEYS if key in c}
        d["cam%d" % k] = e
    return d


def expected_imu(p):
    d = {key: p["imu"][key] for key in IMU_KEYS}
    d["rostopic"] = p["imu_topic"]
    d["update_rate"] = p["imu"]["update_rate"]
    return d


N_INTR = dict(pinhole=4, omni=5, ds=6, eucm=6)
N_DIST = dict(radtan=4, equidistant=4, fov=1, none=0)
DIST_OK = dict(pinhole={"radtan", "equidistant", "fov", "none"}, omni={"radtan", "none"},
               ds={"none"}, eucm={"none"})


def ds_unproject_angle(xi, alpha, mx, my):
    """Off-axis angle (deg) of the DS unprojection of model-plane point m (cameras.md 1.4)."""
    r2 = mx * mx + my * my
    mz = (1 - alpha * alpha * r2) / (alpha * math.sqrt(1 - (2 * alpha - 1) * r2) + 1 - alpha)
    c = (mz * xi + math.sqrt(mz * mz + (1 - xi * xi) * r2)) / (mz * mz + r2)
    ray = [c * mx, c * my, c * mz - xi]
    return math.degrees(math.acos(ray[2] / norm(ray)))


def ds_limit_angle(xi, alpha):
    w1 = alpha / (1 - alpha) if alpha <= 0.5 else (1 - alpha) / alpha
    w2 = (w1 + xi) / math.sqrt(2 * w1 * xi + xi * xi + 1)
    return 90.0 + math.degrees(math.asin(w2))


def ds_project_radius(xi, alpha, theta_deg):
    """Model-plane radius of a ray at theta off-axis (cameras.md 1.4)."""
    th = math.radians(theta_deg)
    x, z = math.sin(th), math.cos(th)
    d1 = 1.0
    k = xi * d1 + z
    d2 = math.sqrt(x * x + k * k)
    return x / (alpha * d2 + (1 - alpha) * k)


def check(presets, strict_files=True):
    try:
        import yaml  # noqa: F401
        have_yaml = True
    except ImportError:
        have_yaml = False
    failures = []

    def req(cond, msg):
        if not cond:
            failures.append(msg)

    print("PyYAML cross-check: %s" % ("yes" if have_yaml else "not installed, skipped"))
    for name, p in presets:
        d = os.path.join(HERE, name)
        cc_path, imu_path = os.path.join(d, "camchain-imucam.yaml"), os.path.join(d, "imu.yaml")
        with open(cc_path) as f:
            cc_text = f.read()
        with open(imu_path) as f:
            imu_text_disk = f.read()
        req(cc_text == camchain_text(name, p), "%s: camchain on disk differs from generator" % name)
        req(imu_text_disk == imu_text(name, p), "%s: imu.yaml on disk differs from generator" % name)
        parsed = mini_parse(cc_text)
        parsed_imu = mini_parse(imu_text_disk)
        req(same(parsed, expected_dict(p)), "%s: parsed camchain != generated values" % name)
        req(same(parsed_imu, expected_imu(p)), "%s: parsed imu.yaml != generated values" % name)
        if have_yaml:
            import yaml
            y = yaml.safe_load(cc_text)
            yi = yaml.safe_load(imu_text_disk)
            req(same(y, parsed), "%s: PyYAML and mini parser disagree (camchain)" % name)
            req(same(yi, parsed_imu), "%s: PyYAML and mini parser disagree (imu)" % name)
        imu = parsed_imu
        req(set(imu) == set(IMU_KEYS + ["rostopic", "update_rate"]), "%s: imu keys" % name)

        cams = [parsed["cam%d" % k] for k in range(len(parsed))]
        req(list(parsed) == ["cam%d" % k for k in range(len(parsed))], "%s: camera keys" % name)
        centres, axes = [], []
        print("\n== %s: %d cameras ==" % (name, len(cams)))
        for k, c in enumerate(cams):
            req(set(c) == set(CAM_KEYS) - ({"T_cn_cnm1"} if k == 0 else set()), "%s cam%d keys" % (name, k))
            m, dm = c["camera_model"], c["distortion_model"]
            req(len(c["intrinsics"]) == N_INTR[m], "%s cam%d intrinsics length" % (name, k))
            req(len(c["distortion_coeffs"]) == N_DIST[dm], "%s cam%d coeffs length" % (name, k))
            req(dm in DIST_OK[m], "%s cam%d %s-%s not allowed" % (name, k, m, dm))
            req(all(isinstance(v, int) for v in c["resolution"]) and len(c["resolution"]) == 2,
                "%s cam%d resolution" % (name, k))
            req(all(isinstance(i, int) and 0 <= i < len(cams) and i != k for i in c["cam_overlaps"]),
                "%s cam%d overlaps" % (name, k))
            T = c["T_cam_imu"]
            req(T[3] == [0.0, 0.0, 0.0, 1.0], "%s cam%d last row" % (name, k))
            err = orthonormality_error(rot(T))
            req(err < 1e-9, "%s cam%d rotation not orthonormal: %.3g" % (name, k, err))
            Ti = rigid_inverse(T)
            centres.append(trans(Ti))
            axes.append([T[2][0], T[2][1], T[2][2]])  # camera z in IMU = 3rd row of R_cam_imu
            if k > 0:
                Tn = c["T_cn_cnm1"]
                # T_cn_cnm1 is a product of two source rotations, so its orthonormality error and the
                # chain residual are up to ~2x the sources' own (HILTI's 9-digit rotations: ~9e-10).
                en = orthonormality_error(rot(Tn))
                req(en < 1e-8, "%s cam%d T_cn_cnm1 rotation not orthonormal: %.3g" % (name, k, en))
                chain = matmul(Tn, cams[k - 1]["T_cam_imu"])
                e = max(abs(chain[i][j] - T[i][j]) for i in range(4) for j in range(4))
                req(e < 1e-8, "%s cam%d T_cn_cnm1*T_cam_imu[n-1] != T_cam_imu[n] (%.3g)" % (name, k, e))
                print("  T_c%d_c%d: orth_err=%.2e, |T_c%d_c%d*T_cam%d_imu - T_cam%d_imu| = %.2e"
                      % (k, k - 1, en, k, k - 1, k - 1, k, e))
            a = axes[-1]
            print("  cam%d %-7s %-11s %4dx%-4d axis_in_imu=(%+.6f, %+.6f, %+.6f) centre=(%+.6f, %+.6f, %+.6f)"
                  " orth_err=%.2e" % (k, m, dm, c["resolution"][0], c["resolution"][1], a[0], a[1], a[2],
                                      centres[-1][0], centres[-1][1], centres[-1][2], err))
        # cam0-cam1 baseline from T_cn_cnm1 and from centres.
        b01 = norm(trans(cams[1]["T_cn_cnm1"]))
        print("  baseline cam0-cam1: |t(T_c1_c0)| = %.9f m (centre distance %.9f m)"
              % (b01, norm(sub(centres[1], centres[0]))))
        ring = name in ("quad_fisheye_omni", "seeker_omni4")
        if ring:
            for k in range(len(cams)):
                j = (k + 1) % len(cams)
                print("  neighbour cam%d-cam%d: %.17g m" % (k, j, norm(sub(centres[j], centres[k]))))

        # ---- per-preset checks against the source numbers ----
        if name == "euroc_stereo":
            req(abs(b01 - 0.110078) < 5e-7, "EuRoC baseline %.9f" % b01)
            t10 = trans(cams[1]["T_cn_cnm1"])
            req(all(abs(a - b) < 5e-10 for a, b in zip(t10, [-0.110073808, 0.000399122, -0.000853703])),
                "EuRoC t_c1_c0 %r" % t10)
            for k, src in enumerate(EUROC):
                R = rot(cams[k]["T_cam_imu"])
                req(all(R[i][j] == src["T_BS"][j][i] for i in range(3) for j in range(3)),
                    "EuRoC cam%d R != T_BS^T" % k)
                prod = matmul(cams[k]["T_cam_imu"], src["T_BS"])
                e = max(abs(prod[i][j] - (i == j)) for i in range(4) for j in range(4))
                req(e < 1e-9, "EuRoC cam%d T_cam_imu*T_BS != I (%.3g)" % (k, e))
                req(cams[k]["intrinsics"] == src["intrinsics"] and cams[k]["distortion_coeffs"] == src["distortion"],
                    "EuRoC cam%d intrinsics" % k)
            req(imu["update_rate"] == 200.0 and imu["rostopic"] == "/imu0", "EuRoC imu")
        if name == "tumvi_stereo":
            req(abs(b01 - 0.10109) < 5e-6, "TUM-VI baseline %.9f" % b01)
            for k, src in enumerate(TUMVI):
                req(cams[k]["T_cam_imu"][:3] == src["T_cam_imu_rows"], "TUM-VI cam%d T_cam_imu rows" % k)
                req(cams[k]["intrinsics"] == src["intrinsics"] and cams[k]["distortion_coeffs"] == src["distortion"],
                    "TUM-VI cam%d intrinsics" % k)
            req(all(abs(a - b) < 5e-5 for a, b in zip(centres[0], [0.0456, -0.0712, -0.0447])),
                "TUM-VI t_imu_cam0 %r" % centres[0])
            req(imu["accelerometer_noise_density"] == 0.0028, "TUM-VI imu")
        if name == "hilti2022_alphasense":
            req(abs(b01 - 0.1082) < 5e-5, "HILTI baseline %.9f" % b01)
            for k, src in enumerate(HILTI):
                R = rot(cams[k]["T_cam_imu"])
                req(all(R[i][j] == src["R_imu_cam"][j][i] for i in range(3) for j in range(3)),
                    "HILTI cam%d R != R_imu_cam^T" % k)
                req(all(abs(a - b) < 1e-9 for a, b in zip(centres[k], src["t_imu_cam"])), "HILTI cam%d t" % k)
                req(dot(axes[k], src["axis"]) > 0.9999, "HILTI cam%d axis" % k)
                req(cams[k]["timeshift_cam_imu"] == src["timeshift"], "HILTI cam%d timeshift" % k)
                req(cams[k]["rostopic"] == "/alphasense/cam%d/image_raw" % k, "HILTI topic")
            req(imu["rostopic"] == "/alphasense/imu" and imu["gyroscope_noise_density"] == 0.00016, "HILTI imu")
        if name in ("quad_fisheye_omni", "seeker_omni4"):
            yaws = QUAD_YAWS if name == "quad_fisheye_omni" else SEEKER_YAWS
            dist = QUAD_RADIUS if name == "quad_fisheye_omni" else SEEKER_CENTRE_DIST
            for k in range(4):
                psi = math.radians(yaws[k])
                want = [math.cos(psi), math.sin(psi), 0.0]
                req(norm(sub(axes[k], want)) < 1e-15, "%s cam%d axis" % (name, k))
                req(norm(sub(centres[k], [dist * v for v in want])) < 1e-15, "%s cam%d centre" % (name, k))
                R = rot(cams[k]["T_cam_imu"])  # rows: camera x, y, z in body
                req(norm(sub(R[1], [0.0, 0.0, -1.0])) == 0.0, "%s cam%d y != down" % (name, k))
                req(norm(sub(R[0], cross(R[1], R[2]))) < 1e-15, "%s cam%d x != y x z" % (name, k))
                req(cams[k]["cam_overlaps"] == sorted([(k - 1) % 4, (k + 1) % 4]), "%s overlaps" % name)
            if name == "seeker_omni4":
                for k in range(4):
                    j = (k + 1) % 4
                    req(abs(norm(sub(centres[j], centres[k])) - 0.05) < 1e-15, "seeker neighbour %d-%d" % (k, j))
                xi, alpha, fu = SEEKER_INTRINSICS[0], SEEKER_INTRINSICS[1], SEEKER_INTRINSICS[2]
                r105 = fu * ds_project_radius(xi, alpha, 105.0)
                edge = ds_unproject_angle(xi, alpha, 319.5 / fu, 0.0)
                lim = ds_limit_angle(xi, alpha)
                lift_r = fu / math.sqrt(2 * alpha - 1) if alpha > 0.5 else float("inf")
                print("  DS: 105 deg off-axis at %.2f px; horizontal edge (319.5 px) = %.2f deg off-axis "
                      "(HFOV %.1f deg); validity limit %.2f deg; unprojection radius limit %.1f px"
                      % (r105, edge, 2 * edge, lim, lift_r))
                req(300.0 < r105 < 319.5 and lim > 105.0 and lift_r > 319.5,
                    "seeker DS coverage")
        if name == "hetero_mix":
            req(abs(b01 - 0.1) < 1e-15, "hetero baseline %.17g" % b01)
            want_axes = [(1, 0, 0), (1, 0, 0), (0, 1, 0), (-1, 0, 0)]
            want_c = [(0.05, 0.05, 0.0), (0.05, -0.05, 0.0), (0.0, 0.06, 0.0), (-0.06, 0.0, 0.0)]
            for k in range(4):
                req(axes[k] == [float(v) for v in want_axes[k]], "hetero cam%d axis exact" % k)
                req(centres[k] == [float(v) for v in want_c[k]], "hetero cam%d centre exact" % k)
            req(cams[2]["intrinsics"] + cams[2]["distortion_coeffs"] == T265_CAM0, "hetero cam2 T265")
            b = TUMVI_DS_CAM0_BASALT
            req(cams[3]["intrinsics"] == [b[4], b[5], b[0], b[1], b[2], b[3]], "hetero cam3 DS order")
        if name in ("quad_fisheye_omni", "seeker_omni4", "hetero_mix"):
            req(imu["gyroscope_noise_density"] == 1.6968e-4 and imu["update_rate"] == 200.0,
                "%s imu" % name)
            req("DESIGNED, NOT CALIBRATED" in cc_text, "%s header says designed" % name)
    print()
    if failures:
        print("CHECK FAILED:")
        for f in failures:
            print("  - " + f)
        return False
    print("All checks passed.")
    return True


def main(argv):
    presets = build_all()
    if "--check" not in argv:
        for path in write_all(presets):
            print("wrote " + path)
    return 0 if check(presets) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
