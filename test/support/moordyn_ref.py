"""MoorDyn (PyPI ``moordyn``) as the reference for networks: the shipped MoorDyn files run as
they are, except that their free points start at a given position and the initial-condition
solve is run to a tight threshold (same physics; MoorDyn's IC solver otherwise stops early)."""
import math
import os
import re

import numpy as np

from mooring_ros.core.kinematics import Pose, Twist, fairlead_kinematics
from support.moordyn_runner import run_moordyn_file

IC_OPTIONS = ["300 TmaxIC", "1e-6 threshIC", "1 dtIC"]


def with_points(path, out, positions, options=IC_OPTIONS, replace_options=()):
    """Copy of MoorDyn file ``path`` with free points at ``positions`` (name -> xyz) and
    ``options`` added to OPTIONS (replacing lines with the same keys)."""
    keys = {o.split()[1].upper() for o in list(options) + list(replace_options)}
    res, sec = [], ""
    for line in open(path).read().splitlines():
        if "---" in line and re.search("[A-Za-z]", line):
            sec = line.upper()
            res.append(line)
            if "OPTIONS" in sec:
                res += list(options) + list(replace_options)
            continue
        p = line.split()
        if "POINTS" in sec and len(p) >= 9 and p[0].isdigit() and f"point{p[0]}" in positions:
            p[2:5] = [f"{c:.10g}" for c in positions[f"point{p[0]}"]]
            line = " ".join(p)
        if "OPTIONS" in sec and len(p) >= 2 and p[1].upper() in keys:
            continue
        res.append(line)
    with open(out, "w") as f:
        f.write("\n".join(res) + "\n")


def coupled_dofs(cfg, poses):
    """MoorDyn's coupled inputs: 6 DOF per coupled body (files with BODIES), else 3 per
    Vessel point in ID order. ``poses``: body name -> (Pose, Twist)."""
    x, v = [], []
    if any(p.kind == "body" and p.body != "platform" for p in cfg.points):
        for b in cfg.bodies:
            pose, tw = poses[b.name]
            roll, pitch, yaw = _euler(pose)
            x += list(pose.position) + [roll, pitch, yaw]
            v += list(tw.linear) + list(tw.angular)
        return x, v
    pose, tw = poses["platform"]
    body = np.array([p.position for p in cfg.points if p.kind == "body"])
    pos, vel, _ = fairlead_kinematics(pose, tw, body)
    return pos.ravel().tolist(), vel.ravel().tolist()


def _euler(pose):
    R = pose.rotation()
    return (math.atan2(R[2, 1], R[2, 2]), -math.asin(R[2, 0]), math.atan2(R[1, 0], R[0, 0]))


def run(path, cfg, motion, times, points=None, workdir="/tmp", net: bool = False):
    """MoorDyn on ``path`` driven by ``motion(t) -> {body: (Pose, Twist)}`` at ``times``.

    Returns the end-B and end-A tensions of every line, (n, L) each (the end segments' of its
    API, or with ``net`` its output file's FAIRTEN and ANCHTEN: :func:`run_moordyn_file`), and
    the free point positions at the end of the initial-condition solve."""
    tmp = os.path.join(workdir, "md_" + os.path.basename(str(path)))
    with_points(path, tmp, points or {})
    pts = {}

    def coupled(t):
        x, v = coupled_dofs(cfg, motion(t))
        return np.array(x), np.array(v)

    fa, an = run_moordyn_file(tmp, coupled, times, len(cfg.lines), free_points=pts, net=net)
    return fa, an, pts


def surge(cfg, amplitude, period, ramp):
    """Body 0 surges A sin(2 pi t / T) times a smooth ramp; the other bodies stay put."""
    w = 2 * math.pi / period

    def motion(t):
        s = min(t / ramp, 1.0)
        g = s * s * (3 - 2 * s)
        dg = (6 * s * (1 - s) / ramp) if t < ramp else 0.0
        x = amplitude * g * math.sin(w * t)
        xd = amplitude * (dg * math.sin(w * t) + g * w * math.cos(w * t))
        out = {}
        for i, b in enumerate(cfg.bodies):
            p = list(b.initial_pose)
            tw = Twist()
            if i == 0:
                p[0] += x
                tw = Twist(np.array([xd, 0.0, 0.0]))
            out[b.name] = (Pose.from_euler(*p), tw)
        return out
    return motion
