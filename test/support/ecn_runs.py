"""Cached ECN harmonic runs shared by the dynamic validation tests (each is seconds long)."""
from functools import lru_cache

from mooring_ros.loads import tension_loops
from support import load

AMPLITUDE = 0.125          # stroke 0.25 m peak to peak (cases.md, 'Motion amplitude')
PERIODS = (1.58, 3.16, 4.74)
N_PERIODS = 8


@lru_cache(maxsize=None)
def dynamic(conf: int, period: float, segments: int = 30, dt_factor: float = 1.0,
            friction: bool = True, integrator: str = "central_difference",
            compression: bool | None = None, periods: int = N_PERIODS):
    cfg = load(f"ecn_conf{conf}").with_segments(segments).with_solver(integrator=integrator)
    if compression is not None:      # None: the config's (real chain, no compression)
        cfg = cfg.with_line_type("din5685a_chain", compression=compression)
    if not friction:
        cfg = cfg.with_seabed(friction_tangential=0.0, friction_normal=0.0)
    if dt_factor != 1.0:
        from mooring_ros.core.system import MooringSystem
        cfg = cfg.with_solver(dt=MooringSystem(cfg).dt * dt_factor, tolerance=0.0)
    return tension_loops.harmonic_run(cfg, "surge", AMPLITUDE, period, periods)


@lru_cache(maxsize=None)
def quasi_static(conf: int, period: float):
    cfg = load(f"ecn_conf{conf}").with_solver(mode="quasi-static")
    return tension_loops.harmonic_run(cfg, "surge", AMPLITUDE, period, 1)
