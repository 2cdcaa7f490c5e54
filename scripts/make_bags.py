"""Make the small bags shipped in bags/ (see bags/README.md). Needs the ROS wheels.

    .venv/bin/python scripts/make_bags.py            # motion bags
    .venv/bin/python scripts/make_bags.py --demo     # also record a 10 s demo run
"""
from __future__ import annotations

import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np

from mooring_ros.core.config import config_path
from mooring_ros.io.motion import Harmonic, HarmonicMotion, TimeSeriesMotion
from mooring_ros.bag import BagWriter
from mooring_ros.ros.conversions import sec_to_stamp
from mooring_ros.ros.motion_publisher import odometry

ROOT = Path(__file__).resolve().parent.parent
BAGS = ROOT / "bags"


def write_motion(name: str, motion, times, config: str) -> None:
    out = BAGS / name
    if out.exists():
        shutil.rmtree(out)
    w = BagWriter(out)
    w.add_config(config_path(config).read_bytes())
    for t in times:
        w.write("/platform/odom", odometry(motion, float(t), sec_to_stamp(float(t)), "world",
                                           "platform"), int(round(t * 1e9)))
    w.close()
    print(f"{out.relative_to(ROOT)}: {len(times)} messages", file=sys.stderr)


def sea_state_motion(duration: float = 200.0, rate: float = 10.0, seed: int = 7):
    """Surge, heave and pitch like a semisubmersible in the site's mean sea (Hs 2.98 m,
    Tp 9.58 s, Table 6.7): a Pierson-Moskowitz-shaped spread of wave-frequency components with
    random phases, plus a slow surge drift near the surge natural period (about 110 s) and a
    small heave resonance at 17.5 s. Illustrative motion, not a hydrodynamic solution."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration + 1e-9, 1.0 / rate)
    w = np.linspace(2 * math.pi / 25.0, 2 * math.pi / 4.0, 40)
    wp, hs = 2 * math.pi / 9.58, 2.98
    S = 5 / 16 * hs ** 2 * wp ** 4 / w ** 5 * np.exp(-1.25 * (wp / w) ** 4)
    amp = np.sqrt(2 * S * (w[1] - w[0]))                  # wave elevation components, m
    q = np.zeros((len(t), 6))
    for row, gain in ((0, 0.35), (2, 0.25), (4, math.radians(0.6))):
        ph = rng.uniform(0, 2 * math.pi, len(w))
        q[:, row] = (gain * amp[None, :] * np.sin(w[None, :] * t[:, None] + ph)).sum(axis=1)
    ramp = np.clip(t / 20.0, 0, 1) ** 2 * (3 - 2 * np.clip(t / 20.0, 0, 1))
    q[:, 0] += 4.0 * np.sin(2 * math.pi * t / 110.0)
    q[:, 2] += 0.3 * np.sin(2 * math.pi * t / 17.5)
    q *= ramp[:, None]
    return TimeSeriesMotion(t, q), t


def main() -> int:
    BAGS.mkdir(exist_ok=True)
    for conf in (1, 2):
        for period in (1.58, 3.16, 4.74):
            motion = HarmonicMotion([Harmonic("surge", 0.125, period)])
            times = motion.times(8 * period, 0.02)
            write_motion(f"ecn_conf{conf}_T{period:.2f}_motion", motion, times, f"ecn_conf{conf}")
    motion, times = sea_state_motion()
    write_motion("oc4_semisubmersible_motion", motion, times, "oc4_semisubmersible")
    if "--demo" in sys.argv:
        out = BAGS / "oc4_demo_run"
        if out.exists():
            shutil.rmtree(out)
        subprocess.run([sys.executable, "-m", "mooring_ros.ros.demo", "--motion", "prescribed",
                        "--duration", "10",
                        "--real-time-factor", "2", "--log", "/dev/null", "--record", str(out)],
                       check=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
