"""The system that runs a config (``simulate``, ``compare``): the lumped-mass
:class:`~.system.MooringSystem`, or for a network in quasi-static mode the catenary network of
:mod:`.catenary_network` (imported only then: scipy's solvers)."""
from __future__ import annotations


def mooring_system(cfg):
    """A :class:`~.catenary_network.QuasiStaticNetwork` for a network in quasi-static mode,
    else a :class:`~.system.MooringSystem`."""
    if cfg.is_network and cfg.solver.mode == "quasi-static":
        from .catenary_network import QuasiStaticNetwork
        return QuasiStaticNetwork(cfg)
    from .system import MooringSystem
    return MooringSystem(cfg)


def node_system(spec, mode: str | None = None, integrator: str | None = None,
                dt: float | None = None, start_up: str | None = None):
    """The config and the system of ``mooring_node`` and ``replay`` for ``spec`` (a path or a
    shipped config's name) with the node's solver options (None or '': the config's): a
    :class:`~.rigid_lines_driven.DrivenRigidLineSystem` for a MoorDyn file with lines and rods
    or free bodies, else a :class:`~.system.MooringSystem`."""
    from .rigid_lines_driven import build, rigid_lines_file
    path = rigid_lines_file(spec)
    if path is not None:
        system = build(path, mode, integrator, dt, start_up)
        return system.cfg, system
    from .config import load_config
    from .system import MooringSystem
    cfg = load_config(spec).overridden(mode=mode or None, integrator=integrator or None, dt=dt)
    if start_up:
        cfg = cfg.with_start_up(method=start_up)
    return cfg, MooringSystem(cfg)


def node_config(spec):
    """The config ``mooring_node`` runs for ``spec`` (:func:`node_system`'s, not built)."""
    from .rigid_lines_driven import rigid_lines_file
    path = rigid_lines_file(spec)
    if path is None:
        from .config import load_config
        return load_config(spec)
    from .config import from_dict
    from .moordyn_file import parse
    return from_dict(parse(path.read_text(), path.name, folder=path.parent,
                           rigid=True).config, source=path.name)
