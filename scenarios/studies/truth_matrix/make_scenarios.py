#!/usr/bin/env python3
"""Write the truth matrix's scenario files: every scene x motion as NAME.yaml beside this script.

Usage: python3 scenarios/studies/truth_matrix/make_scenarios.py    (standard library only)

Scenes: room, tiles and plain (the room's geometry: 6 x 5 x 3 m; tiles with repeated texture,
plain with plain walls and ceiling), corridor (20 x 2 x 2.5 m) and hall (30 x 20 x 8 m).
Motions, each 1 s at rest (the filter's static initialisation) then 6 s of motion:
  walk     a slow walk (~0.6 m/s) on an ellipse with a walker's bob and sway;
  fast     ~2 m/s on a figure-8 (a lissajous weave in the corridor), the yaw swinging 30 deg at
           1 Hz on top of the heading: turn rates beyond 180 deg/s;
  rotate   rotation-dominant: a 0.1 m circle with the yaw swinging 60 deg and roll and pitch 20 deg;
  hover    a hovering drone: waypoints 5-15 cm apart held for about a second each (the spline
           through repeated waypoints moves by millimetres there), yawing 30 deg between spells.
Each scenario also runs on its own: spherebench sim scenarios/studies/truth_matrix/room_walk.yaml -o OUT.
Peak speed and turn rate of each parametric motion are printed (sampled, 1 ms steps).
"""

import math
import os

HERE = os.path.dirname(os.path.abspath(__file__))

SCENES = {
    # scene: (geometry, landmark count, max landmark depth m)
    "room": ("room", 2000, 20.0),
    "tiles": ("room", 2000, 20.0),
    "plain": ("room", 2000, 20.0),
    "corridor": ("corridor", 2000, 25.0),
    "hall": ("hall", 4000, 40.0),
}

# Parametric motions per geometry: kind, centre, amplitude, frequency, phase, attitude amplitude
# (deg) and frequency. Room-like geometries keep x in [-1.5, 1.5], y in [-1.2, 1.2] (>= 0.5 m from
# walls and furniture); the corridor keeps |y| <= 0.4 (walls at +-1); the hall stays 6 m inside.
MOTIONS = {
    "room": {
        "walk": ("circle", [0.0, 0.0, 1.3], [1.2, 1.0, 0.03], [0.08, 0.08, 1.8], [0.0, 0.0, 0.0], [3.0, 3.0, 5.0], [0.9, 1.8, 0.3]),
        "fast": ("figure8", [0.0, 0.0, 1.3], [1.5, 0.9, 0.1], [0.136, 0.0, 0.5], [0.0, 0.0, 0.0], [5.0, 5.0, 30.0], [0.7, 0.6, 1.0]),
        "rotate": ("circle", [0.0, 0.0, 1.3], [0.1, 0.1, 0.05], [0.15, 0.15, 0.3], [0.0, 0.0, 0.0], [20.0, 20.0, 60.0], [0.2, 0.25, 0.3]),
    },
    "corridor": {
        "walk": ("lissajous", [0.0, 0.0, 1.3], [5.0, 0.2, 0.03], [0.02, 0.1, 1.8], [0.0, math.pi / 2, 0.0], [3.0, 3.0, 5.0], [0.9, 1.8, 0.3]),
        "fast": ("lissajous", [0.0, 0.0, 1.3], [7.0, 0.35, 0.1], [0.045, 0.4, 0.5], [0.0, math.pi / 2, 0.0], [5.0, 5.0, 30.0], [0.7, 0.6, 1.0]),
        "rotate": ("circle", [0.0, 0.0, 1.3], [0.1, 0.1, 0.05], [0.15, 0.15, 0.3], [0.0, 0.0, 0.0], [20.0, 20.0, 60.0], [0.2, 0.25, 0.3]),
    },
    "hall": {
        "walk": ("circle", [0.0, 0.0, 1.5], [6.0, 4.0, 0.03], [0.02, 0.02, 1.8], [0.0, 0.0, 0.0], [3.0, 3.0, 5.0], [0.9, 1.8, 0.3]),
        "fast": ("figure8", [0.0, 0.0, 1.5], [6.0, 3.0, 0.2], [0.0375, 0.0, 0.5], [0.0, 0.0, 0.0], [5.0, 5.0, 30.0], [0.7, 0.6, 1.0]),
        "rotate": ("circle", [0.0, 0.0, 1.5], [0.1, 0.1, 0.05], [0.15, 0.15, 0.3], [0.0, 0.0, 0.0], [20.0, 20.0, 60.0], [0.2, 0.25, 0.3]),
    },
}

# Hover: (t_s, offset from the centre [m], yaw deg); the centre per geometry.
HOVER_CENTRE = {"room": [0.0, 0.0, 1.3], "corridor": [0.0, 0.0, 1.3], "hall": [0.0, 0.0, 1.5]}
HOVER = [
    (0.0, [0.0, 0.0, 0.0], 0.0),
    (1.0, [0.0, 0.0, 0.0], 0.0),
    (1.8, [0.1, 0.05, 0.05], 30.0),
    (2.8, [0.1, 0.05, 0.05], 30.0),
    (3.6, [0.0, 0.15, -0.05], 60.0),
    (4.6, [0.0, 0.15, -0.05], 60.0),
    (5.4, [-0.1, 0.0, 0.0], 30.0),
    (6.0, [-0.1, 0.0, 0.0], 30.0),
]

STATIC_S = 1.0
DURATION_S = 6.0


def ramp_tau(s, ramp):
    """The parametric kinds' warped time (motion/trajectory.h) with a static start."""
    if s >= ramp:
        return s - ramp / 2.0
    u = s / ramp
    return ramp * (7 * u**5 - 14 * u**6 + 10 * u**7 - 2.5 * u**8)


def path(kind, c, a, f, ph, tau):
    th = 2 * math.pi * f[0] * tau + ph[0]
    if kind == "circle":
        x, y = c[0] + a[0] * math.cos(th), c[1] + a[1] * math.sin(th)
    elif kind == "figure8":
        x, y = c[0] + a[0] * math.sin(th), c[1] + a[1] * math.sin(2 * th)
    else:
        x, y = c[0] + a[0] * math.sin(th), c[1] + a[1] * math.sin(2 * math.pi * f[1] * tau + ph[1])
    return x, y


def peaks(m):
    """Peak horizontal speed (m/s) and peak yaw rate (deg/s) over the moving part, sampled."""
    kind, c, a, f, ph, att, attf = m
    ramp = min(2.0, DURATION_S / 2.0)
    dt = 1e-3
    v_max = w_max = 0.0
    prev = None
    for i in range(int(DURATION_S / dt)):
        s = i * dt
        tau = ramp_tau(s, ramp)
        x, y = path(kind, c, a, f, ph, tau)
        yaw = math.radians(att[2]) * math.sin(2 * math.pi * attf[2] * tau)
        if prev is not None:
            px, py, pyaw, pheading = prev
            vx, vy = (x - px) / dt, (y - py) / dt
            heading = math.atan2(vy, vx) if math.hypot(vx, vy) > 1e-6 else pheading
            v_max = max(v_max, math.hypot(vx, vy))
            if pheading is not None:
                dh = math.atan2(math.sin(heading - pheading), math.cos(heading - pheading))
                w_max = max(w_max, abs(dh + yaw - pyaw) / dt)
            prev = (x, y, yaw, heading)
        else:
            prev = (x, y, yaw, None)
    return v_max, math.degrees(w_max)


def fmt(v):
    return "[" + ", ".join(repr(float(x)) for x in v) + "]"


HEADER = """# Truth matrix scenario: {scene} x {motion} (written by make_scenarios.py beside this file; edit
# that, not this).
# {what}
# In the study (../truth_matrix.yaml) the rig is replaced by each study rig and the seed by each
# study seed.
name: matrix_{scene}_{motion}
seed: 1
scene: {scene}
rig: seeker_omni4              # replaced in the study; its IMU (ADIS16448-like) stays
camera_rate_hz: 20
imu_rate_hz: 200
clearance_m: 0.1

"""

TAIL = """
render:
  supersample: 1               # the study's cost is its sequences
  brightness: 1.0

noise:
  pixel_sigma_px: 0.0          # the written tracks are exact truth (truth_features adds its own noise)
  imu: true

landmarks:
  count: {count}
  min_depth_m: 0.1
  max_depth_m: {depth}

output:
  depth: true                  # the track variant's truth
  masks: false
  rgb: false
"""

WHAT = {
    "walk": "A slow walk, ~0.6 m/s, with a walker's bob and sway.",
    "fast": "Fast: ~2 m/s, the yaw swinging 30 deg at 1 Hz on the heading (turns beyond 180 deg/s).",
    "rotate": "Rotation-dominant: a 0.1 m circle, yaw swinging 60 deg, roll and pitch 20 deg.",
    "hover": "Hovering: waypoints 5-15 cm apart, each held about a second, yawing 30 deg between them.",
}


def write(scene, motion):
    geometry, count, depth = SCENES[scene]
    text = HEADER.format(scene=scene, motion=motion, what=WHAT[motion])
    if motion == "hover":
        c = HOVER_CENTRE[geometry]
        text += "trajectory:\n  kind: waypoints\n  static_start_s: {}\n  waypoints:\n".format(STATIC_S)
        for t, d, yaw in HOVER:
            p = [c[i] + d[i] for i in range(3)]
            text += "    - {{t_s: {}, p_m: {}, rpy_deg: [0.0, 0.0, {}]}}\n".format(t, fmt(p), yaw)
        peak = ""
    else:
        kind, c, a, f, ph, att, attf = MOTIONS[geometry][motion]
        v, w = peaks(MOTIONS[geometry][motion])
        peak = "  # peak horizontal speed {:.2f} m/s, peak yaw rate {:.0f} deg/s".format(v, w)
        text += ("trajectory:{peak}\n  kind: {kind}\n  static_start_s: {s}\n  duration_s: {d}\n  centre_m: {c}\n"
                 "  amplitude_m: {a}\n  frequency_hz: {f}\n  phase_rad: {ph}\n  attitude_amplitude_deg: {att}\n"
                 "  attitude_frequency_hz: {attf}\n").format(peak=peak, kind=kind, s=STATIC_S, d=DURATION_S, c=fmt(c),
                                                            a=fmt(a), f=fmt(f), ph=fmt(ph), att=fmt(att), attf=fmt(attf))
    text += TAIL.format(count=count, depth=depth)
    name = "{}_{}.yaml".format(scene, motion)
    with open(os.path.join(HERE, name), "w") as fh:
        fh.write(text)
    print(name + (peak.replace("  #", ":") if peak else ""))


def main():
    for scene in SCENES:
        for motion in ("walk", "fast", "rotate", "hover"):
            write(scene, motion)


if __name__ == "__main__":
    main()
