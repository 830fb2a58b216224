#!/usr/bin/python3
"""An independent re-implementation of what `evo_ape` (github MichaelGrupp/evo) computes for the
translation APE, the oracle of the repeated-timestamp tests (tests/eval/cli_eval_test.cpp).

It follows evo's code step by step, in numpy and float seconds as evo works:
  reading   evo/tools/file_interface.py: read_tum_trajectory_file (space-separated rows of 8, '#'
            lines skipped, every row kept: repeated stamps are NOT removed) and
            read_euroc_csv_trajectory (comma-separated, t_ns / 1e9, p xyz, q wxyz)
  sync      evo/core/sync.py: associate_trajectories iterates the SHORTER trajectory (the
            estimate when both are as long) and matching_time_indices takes, for each of its
            stamps, np.argmin(|stamps_long - stamp|) and keeps it when <= max_diff (0.01 s by
            default). argmin returns the first of equal values, so a stamp repeated in the longer
            trajectory matches its FIRST row; a stamp repeated in the shorter one is matched once
            per row (both rows count).
  align     evo/core/trajectory.py align -> evo/core/geometry.py umeyama_alignment on the matched
            positions (-a: rotation + translation; -as: with scale)
  APE       evo/core/metrics.py APE, PoseRelation.translation_part: |p_est - p_ref| per pair, and
            rmse = sqrt(mean(e^2)), mean, median, max.

Usage (the system python3, which has numpy):
  /usr/bin/python3 evo_reference.py --ref FILE [--ref-format tum|euroc] --est FILE
                                    [--align none|se3|sim3] [--max-diff 0.01] [--offset 0]
Prints one JSON object: pose counts, matched pairs and the APE statistics in metres.
"""
import argparse
import json

import numpy as np


class EvoReferenceError(Exception):
    pass


def _rows(path, delim):
    # csv_read_matrix: lines starting with '#' are skipped; csv.reader splits at the delimiter.
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                continue
            line = line.rstrip("\r\n")
            if not line:
                continue  # csv.reader yields [] for an empty line; evo's np.array would then fail
            out.append(line.split(delim))
    return out


def read_tum(path):
    raw = _rows(path, " ")
    if not raw or len(raw[0]) != 8:
        raise EvoReferenceError(path + ": TUM trajectory files must have 8 entries per row")
    mat = np.array(raw).astype(float)
    return mat[:, 0], mat[:, 1:4]


def read_euroc(path):
    raw = _rows(path, ",")
    if not raw or len(raw[0]) < 8:
        raise EvoReferenceError(path + ": EuRoC ground truth must have at least 8 entries per row")
    mat = np.array(raw).astype(float)
    return np.divide(mat[:, 0], 1e9), mat[:, 1:4]


def matching_time_indices(stamps_1, stamps_2, max_diff=0.01, offset_2=0.0):
    stamps_2 = stamps_2 + offset_2
    idx_1, idx_2 = [], []
    for i1, s1 in enumerate(stamps_1):
        diffs = np.abs(stamps_2 - s1)
        i2 = int(np.argmin(diffs))
        if diffs[i2] <= max_diff:
            idx_1.append(i1)
            idx_2.append(i2)
    return idx_1, idx_2


def associate(ref_stamps, est_stamps, max_diff, offset):
    # traj_1 = reference, traj_2 = estimate, as evo_ape calls it.
    snd_longer = len(est_stamps) > len(ref_stamps)
    if snd_longer:
        short_idx, long_idx = matching_time_indices(ref_stamps, est_stamps, max_diff, offset)
        return short_idx, long_idx  # (ref, est)
    short_idx, long_idx = matching_time_indices(est_stamps, ref_stamps, max_diff, -offset)
    return long_idx, short_idx  # (ref, est)


def umeyama(x, y, with_scale):
    # x, y: 3 x n; returns r, t, c with y ~ c r x + t.
    m, n = x.shape
    mean_x = x.mean(axis=1)
    mean_y = y.mean(axis=1)
    sigma_x = 1.0 / n * (np.linalg.norm(x - mean_x[:, np.newaxis]) ** 2)
    outer_sum = np.zeros((m, m))
    for i in range(n):
        outer_sum += np.outer((y[:, i] - mean_y), (x[:, i] - mean_x))
    cov_xy = np.multiply(1.0 / n, outer_sum)
    u, d, v = np.linalg.svd(cov_xy)
    if np.count_nonzero(d > np.finfo(d.dtype).eps) < m - 1:
        raise EvoReferenceError("degenerate covariance rank, Umeyama alignment is not possible")
    s = np.eye(m)
    if np.linalg.det(u) * np.linalg.det(v) < 0.0:
        s[m - 1, m - 1] = -1
    r = u.dot(s).dot(v)
    c = 1 / sigma_x * np.trace(np.diag(d).dot(s)) if with_scale else 1.0
    t = mean_y - np.multiply(c, r.dot(mean_x))
    return r, t, c


def ape_translation(ref_file, ref_format, est_file, align="se3", max_diff=0.01, offset=0.0):
    ref_t, ref_p = (read_euroc if ref_format == "euroc" else read_tum)(ref_file)
    est_t, est_p = read_tum(est_file)
    ref_idx, est_idx = associate(ref_t, est_t, max_diff, offset)
    if not ref_idx:
        raise EvoReferenceError("found no matching timestamps")
    p_ref = ref_p[ref_idx]
    p_est = est_p[est_idx]
    if align != "none":
        r, t, c = umeyama(p_est.T, p_ref.T, align == "sim3")
        p_est = (c * (r @ p_est.T)).T + t  # evo: scale(s), then transform(se3(r, t))
    e = np.linalg.norm(p_est - p_ref, axis=1)
    return {
        "ref_poses": int(len(ref_t)),
        "est_poses": int(len(est_t)),
        "matched": int(len(e)),
        "ref_rows_matched_at_repeats": sorted({int(i) for i in ref_idx
                                               if np.count_nonzero(ref_t == ref_t[i]) > 1}),
        "est_rows_matched_at_repeats": sorted({int(i) for i in est_idx
                                               if np.count_nonzero(est_t == est_t[i]) > 1}),
        "rmse": float(np.sqrt(np.mean(e ** 2))),
        "mean": float(np.mean(e)),
        "median": float(np.median(e)),
        "max": float(np.max(e)),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ref", required=True)
    ap.add_argument("--ref-format", choices=["tum", "euroc"], default="tum")
    ap.add_argument("--est", required=True)
    ap.add_argument("--align", choices=["none", "se3", "sim3"], default="se3")
    ap.add_argument("--max-diff", type=float, default=0.01)
    ap.add_argument("--offset", type=float, default=0.0)
    a = ap.parse_args()
    r = ape_translation(a.ref, a.ref_format, a.est, a.align, a.max_diff, a.offset)
    print(json.dumps({k: (repr(v) if isinstance(v, float) else v) for k, v in r.items()}, indent=1))


if __name__ == "__main__":
    main()
