"""Compiled kernel of the lumped-mass lines (numba, cached on disk), by role:

- :mod:`.bed`: the seabed's height at (x, y) (bathymetry);
- :mod:`.data`: the lines' arrays and the line ends as named structures (numba structrefs);
- :mod:`.rigid`: the rods and free bodies (MoorDyn v2), their rows after the line nodes';
- :mod:`.forces`: the nodal forces and the mass solve (thesis eqs. 4.4-4.11, 4.80-4.87), the
  friction commit, the fluid at the nodes, the static Jacobian;
- :mod:`.schemes`: the time schemes, each written once (central difference, RK4, RKN, ABM);
- :mod:`.implicit`: the implicit scheme (generalised-alpha, linearly implicit), its system
  solved along the lines by :mod:`.banded` (block tridiagonal, 3x3 blocks);
- :mod:`.tick`: the one-call tick, the body's points (the one quaternion rotation), the motion
  check, the end loads and the outputs' compiled parts; :mod:`.implicit_tick` the implicit
  scheme's one-call tick; :mod:`.block` many ticks in one call, the step control compiled.
"""
from .bed import bed_height, bed_heights  # noqa: F401
from .rigid import RigidArrays, new_rigid_arrays  # noqa: F401
from .data import EndMap, LineArrays, new_end_map, new_line_arrays  # noqa: F401
from .forces import (commit_friction, empty_like_nodes, fluid_at, nodal_forces,  # noqa: F401
                     solve_mass, static_jacobian)
from .schemes import (advance_abm, advance_central_difference, advance_rk4,  # noqa: F401
                      advance_rkn)
from .implicit import advance_generalized_alpha  # noqa: F401
from .tick import (TICK_BAD_MOTION, TICK_DONE, TICK_NON_FINITE, TickResult,  # noqa: F401
                   assemble_ends, end_loads, line_ends, max_relative_change, motion_ok,
                   rigid_points, rigid_points_of_poses, rotation,
                   tick_central_difference)
