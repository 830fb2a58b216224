#!/usr/bin/python3
"""Writes the two estimates of the repeated-timestamp evaluation fixtures (see README.md).

Each estimate is its ground truth with a known perturbation: expressed in another frame
(p_est = R0^T (p_gt - t0), R_est = R0^T R_gt) plus a deterministic position wobble of 1 mm
(fr2_desk, a 0.2 m path) or 3 mm (EuRoC), so that an SE(3) alignment removes the frame and leaves
about the wobble as the error (on the short, nearly straight fr2_desk path the rotation about the
path is weakly determined, so the fit there is not R0).

  fr2_desk_estimate.txt    30 Hz stamps (6 decimals) over the TUM RGB-D fr2_desk excerpt; one
                           stamp's nearest truth row is the repeated 1311868229.5760, and its
                           pose is the FIRST of the two truth rows listed there.
  euroc_v101_float_seconds_estimate.txt
                           one pose per row of the real EuRoC V1_01 ground-truth slice
                           (../shared/data/euroc_v101_micro), stamps printed as 6-decimal float
                           seconds; at three frames the estimator also wrote its pose 300 ns
                           later (8 mm on), which prints as the same microsecond: a repeated stamp.

Usage (the system python3, which has numpy):
  /usr/bin/python3 make_repeated_stamp_estimates.py [SHARED_DIR]   (default ../../../../shared)
"""
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def rot(axis, a):
    c, s = math.cos(a), math.sin(a)
    if axis == "x":
        return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])
    if axis == "y":
        return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


R0 = rot("z", 0.7) @ rot("y", 0.2) @ rot("x", -0.1)
T0 = np.array([0.4, -1.1, 0.25])


def quat_to_matrix(w, x, y, z):
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


def matrix_to_quat(R):
    # Shepperd's method; w >= 0.
    t = np.trace(R)
    if t > 0:
        s = math.sqrt(t + 1.0) * 2
        q = [0.25 * s, (R[2, 1] - R[1, 2]) / s, (R[0, 2] - R[2, 0]) / s, (R[1, 0] - R[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(R)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = math.sqrt(1.0 + R[i, i] - R[j, j] - R[k, k]) * 2
        q = [0.0, 0.0, 0.0, 0.0]
        q[0] = (R[k, j] - R[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (R[j, i] + R[i, j]) / s
        q[1 + k] = (R[k, i] + R[i, k]) / s
    if q[0] < 0:
        q = [-v for v in q]
    return q


def wobble(k, amplitude_m):
    return amplitude_m * np.array([math.sin(1.3 * k), math.cos(0.7 * k), math.sin(0.4 * k + 1.0)])


def estimate_row(stamp_text, p_gt, q_gt_wxyz, k, amplitude_m, extra=np.zeros(3)):
    p = R0.T @ (np.asarray(p_gt) - T0) + wobble(k, amplitude_m) + extra
    w, x, y, z = matrix_to_quat(R0.T @ quat_to_matrix(*q_gt_wxyz))
    return "%s %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n" % (stamp_text, p[0], p[1], p[2], x, y, z, w)


def fr2_desk():
    rows = []
    with open(os.path.join(HERE, "fr2_desk_groundtruth_excerpt.txt")) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = line.split()
            rows.append((v[0], [float(a) for a in v[1:4]], [float(v[7])] + [float(a) for a in v[4:7]]))
    out = "# timestamp tx ty tz qx qy qz qw (estimate of the fr2_desk excerpt: truth in another frame + wobble)\n"
    stamps_us = [1311868229243300 + round(k * 1e6 / 30.0) for k in range(24)]
    for k, t_us in enumerate(stamps_us):
        t = t_us * 1e-6
        # The nearest truth row; on a repeated stamp the first of its rows (min() keeps the first).
        best = min(range(len(rows)), key=lambda i: abs(float(rows[i][0]) - t))
        stamp = "%d.%06d" % (t_us // 1000000, t_us % 1000000)
        out += estimate_row(stamp, rows[best][1], rows[best][2], k, 0.001)
    with open(os.path.join(HERE, "fr2_desk_estimate.txt"), "w") as f:
        f.write(out)


def euroc(shared):
    gt = []
    with open(os.path.join(shared, "data", "euroc_v101_micro", "mav0", "state_groundtruth_estimate0", "data.csv")) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            v = line.strip().split(",")
            gt.append((int(v[0]), [float(a) for a in v[1:4]], [float(a) for a in v[4:8]]))

    def us_text(t_ns):
        us = (t_ns + 500) // 1000
        return "%d.%06d" % (us // 1000000, us % 1000000)

    out = "# timestamp[s] tx ty tz qx qy qz qw (float-seconds estimate of EuRoC V1_01: truth in another frame + wobble)\n"
    repeats = set()
    for k in (500, 1500, 2500):
        # The first frame from k on whose stamp + 300 ns prints as the same microsecond.
        while us_text(gt[k][0] + 300) != us_text(gt[k][0]):
            k += 1
        repeats.add(k)
    for k, (t_ns, p, q) in enumerate(gt):
        out += estimate_row(us_text(t_ns), p, q, k, 0.003)
        if k in repeats:
            out += estimate_row(us_text(t_ns + 300), p, q, k, 0.003, extra=np.array([0.008, 0.0, 0.0]))
    with open(os.path.join(HERE, "euroc_v101_float_seconds_estimate.txt"), "w") as f:
        f.write(out)


if __name__ == "__main__":
    fr2_desk()
    euroc(sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "..", "..", "..", "..", "shared"))
