"""Compile the solver's numba kernels once into their on-disk cache (scripts/setup.sh runs it).

numba compiles each kernel on its first call and keeps it in the package's cache
(cache=True, in mooring_ros/__pycache__/numba-<hash of the compiled sources>:
mooring_ros/_numba_cache.py); on a fresh clone or after a change to a kernel that first call
costs tens of seconds of CPU in whichever process meets it first (the first test, the demo's
node). This walks every kernel a shipped config reaches: each
integrator on a classic and a network config, the quasi-static catenary, waves on the lines,
the lines in parallel, the node's plausibility checks, the implicit scheme, simulate's blocks
of rows, and MoorDyn files' rods and free bodies, alone and with lines (the reference cases of
test/moordyn_cases).
"""
from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

from mooring_ros.core.config import load_config
from mooring_ros.core.kinematics import Pose, Twist
from mooring_ros.core.system import MooringSystem
from mooring_ros.core.model import Waves
from mooring_ros.session import Session
from mooring_ros.session.settings import defaults

INTEGRATORS = ("central_difference", "rkn", "abm", "rk4")


def _run(cfg, ticks: int = 3) -> None:
    system = MooringSystem(cfg)
    pose = Pose.from_euler(*cfg.initial_pose)
    for k in range(ticks):
        system.step(0.01 * k, pose, Twist(linear=np.array([0.1, 0.0, 0.0])))


def _block(cfg) -> None:
    """simulate's blocks of rows (MooringSystem.step_block: kernel/block.py, both schemes and
    the implicit scheme's rows inside its steps, kernel/span.py)."""
    system = MooringSystem(cfg)
    system.step(0.0, Pose.from_euler(*cfg.initial_pose))
    times = 0.01 * np.arange(1, 6)
    pos = np.tile(np.array(cfg.initial_pose[:3], dtype=float), (5, 1))
    quat = np.tile(Pose.from_euler(*cfg.initial_pose).orientation, (5, 1))
    block = system.step_block(times, pos, quat, np.zeros((5, 3)), np.zeros((5, 3)))
    assert block is not None and block.done == len(times)


def _rigid(cases: Path) -> None:
    """Rods alone, lines on rods and bodies (simulate's and the node's systems)."""
    import logging

    from mooring_ros.core import rigid, rigid_lines, rigid_lines_driven

    if not cases.is_dir():
        return
    logging.getLogger("mooring_ros").setLevel(logging.ERROR)    # (the files' start warnings)
    rigid.RigidSystem(rigid.load_model(cases / "rod_sinking.dat")).advance(0.01)
    rigid_lines.load(cases / "body_three_lines.dat").advance(0.01)
    node = rigid_lines_driven.build(cases / "body_three_lines.dat")
    node.initialize(0.0, Pose())
    node.step(0.01, Pose())


def main() -> int:
    began = time.monotonic()
    for name in ("oc4_semisubmersible", "chain_polyester_clump"):
        cfg = load_config(name)
        for integrator in INTEGRATORS:
            for tolerance in (0.0, cfg.solver.tolerance):
                _run(cfg.with_solver(integrator=integrator, tolerance=tolerance, dt=0.0))
    oc4 = load_config("oc4_semisubmersible")
    _run(oc4.with_solver(mode="quasi-static"))
    _run(oc4.with_solver(threads=2))
    _run(oc4.with_environment(waves=Waves(type="regular", height=2.0, period=10.0)))
    _run(oc4.with_solver(integrator="generalized_alpha"))
    _block(oc4.with_solver(integrator="generalized_alpha"))
    _run(oc4.with_solver(integrator="auto"))          # (the knots' jumps, the switches)
    _block(oc4.with_solver(integrator="auto"))
    Session(defaults(config="oc4_semisubmersible"), lambda *a: None)   # the node's checks
    _rigid(Path(__file__).resolve().parent.parent / "test" / "moordyn_cases")
    print(f"warm_kernels: numba kernels compiled in {time.monotonic() - began:.0f} s",
          file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
