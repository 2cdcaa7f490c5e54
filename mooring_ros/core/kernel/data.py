"""The kernel's data: the arrays of the lines (:class:`~mooring_ros.core.line.LineSet`) as
one named structure the compiled functions take (a numba structref, passed by reference: one
pointer per call, where a tuple of arrays is unboxed array by array).

The fields (thesis section 4.4 for the physics, :func:`~.forces.nodal_forces` for each one):

- per segment: ``a_idx`` (its first node), ``l0``, ``EA``, ``cEA`` (Rayleigh damping, eq. 4.6),
  ``C2``/``C3`` (tangential/normal drag, eqs. 4.9-4.10), ``C4`` (normal added mass, eq. 4.11),
  ``comp`` (carries compression), ``T`` (its axial force, written);
- per node: ``weight_z`` (weight in air), ``buoy``, ``dsub`` (size over which the wet fraction
  fades), ``rhoV``, ``mass``, ``free`` (integrated), ``grp`` (its free point, -1: none), the
  fluid ``Uf``, ``Af``, ``eta_f``; the seabed (eqs. 4.80-4.86): ``Lf``, ``z_contact``, ``K``,
  ``D``, ``Kf``, stick origins ``p0``, ``friction`` (on), ``Cft``/``Cfn``; the bathymetry
  ``bed`` (:mod:`.bed`, a (1, 1) table on a flat bed); the nonlinear axial tables ``tab``,
  ``tab_ptr``, ``seg_tab`` (:mod:`.tables`; ``seg_tab`` with no rows: none); the bending
  stiffness ``EI`` per segment (:mod:`.bending`; no rows: none);
- the kernel's buffers (written): ``F``, ``am``, ``q``, ``f_bed``, ``th``, ``fmax_t``,
  ``fmax_n``, ``on``, ``ct_n``, ``cn_n``; ``every`` (all node indices);
- the free points: ``g_ptr``/``g_nodes`` (their nodes), ``g_load``, ``g_mass``, ``Fg``;
- ``rigid``: the rods and free bodies (:class:`~.rigid.RigidArrays`; None for lines alone,
  which prunes their terms at compile time), whose state rows follow the line nodes' in the
  arrays the schemes advance;
- ``vis``: the viscoelastic segments (:mod:`.visco`; no rows: none), their state rows after
  the nodes' too.

The arrays are shared with the LineSet (not copies): what the kernel writes, the LineSet sees.
"""
from __future__ import annotations

from numba import njit, types
from numba.experimental import structref

FIELDS = ("a_idx", "l0", "EA", "cEA", "C2", "C3", "C4", "comp", "weight_z", "Uf", "Lf",
          "z_contact", "K", "D", "free", "friction", "Kf", "Cft", "Cfn", "p0", "F", "am", "q", "T",
          "f_bed", "th", "fmax_t", "fmax_n", "on", "mass", "ct_n", "cn_n", "every", "buoy", "dsub",
          "grp", "g_ptr", "g_nodes", "g_load", "g_mass", "Fg", "Af", "eta_f", "rhoV", "bed",
          "tab", "tab_ptr", "seg_tab", "EI", "rigid", "vis")


@structref.register
class LineArraysType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class LineArrays(structref.StructRefProxy):
    """The lines' arrays by name (:data:`FIELDS`); built by :func:`new_line_arrays`."""


structref.define_proxy(LineArrays, LineArraysType, list(FIELDS))


@njit(cache=True)
def new_line_arrays(a_idx, l0, EA, cEA, C2, C3, C4, comp, weight_z, Uf, Lf, z_contact, K, D, free,
                    friction, Kf, Cft, Cfn, p0, F, am, q, T, f_bed, th, fmax_t, fmax_n, on, mass,
                    ct_n, cn_n, every, buoy, dsub, grp, g_ptr, g_nodes, g_load, g_mass, Fg, Af,
                    eta_f, rhoV, bed, tab, tab_ptr, seg_tab, EI, rigid, vis):
    """A :class:`LineArrays` of these arrays, in the order of :data:`FIELDS` (compiled and
    cached: the proxy's own constructor would be compiled again in every process)."""
    return LineArrays(a_idx, l0, EA, cEA, C2, C3, C4, comp, weight_z, Uf, Lf, z_contact, K, D,
                      free, friction, Kf, Cft, Cfn, p0, F, am, q, T, f_bed, th, fmax_t, fmax_n, on,
                      mass, ct_n, cn_n, every, buoy, dsub, grp, g_ptr, g_nodes, g_load, g_mass, Fg,
                      Af, eta_f, rhoV, bed, tab, tab_ptr, seg_tab, EI, rigid, vis)


#: where the line ends are, for the one-call tick and the end loads (MooringSystem._map_nodes,
#: built again after a failure): the body's points in its frame (``local``), the moving and
#: fixed nodes and the fixed ones' positions, the end nodes (rows 2j: end A, 2j + 1: end B),
#: their row among the moving nodes (-1: none) and body (-1), released ends (flat and (L, 2)),
#: anchors resting on the seabed, the first node's weight, the lines' first node, first and last
#: segment, anchors meant to stay on the seabed, the uplift tolerance, scratch (``acc``: the
#: nodes' accelerations, ``f_end``, ``C``: the Hermite path's coefficients) and the number of
#: bodies
END_FIELDS = ("local", "fair", "anch", "anchor_pos", "ends", "end_row", "released", "end_body",
              "rest", "w_first", "first", "first_seg", "last_seg", "released2", "on_seabed",
              "tolerance", "acc", "f_end", "C", "n_bodies")


@structref.register
class EndMapType(types.StructRef):
    def preprocess_fields(self, fields):
        return tuple((name, types.unliteral(typ)) for name, typ in fields)


class EndMap(structref.StructRefProxy):
    """The line ends by name (:data:`END_FIELDS`); built by :func:`new_end_map`."""


structref.define_proxy(EndMap, EndMapType, list(END_FIELDS))


@njit(cache=True)
def new_end_map(local, fair, anch, anchor_pos, ends, end_row, released, end_body, rest, w_first,
                first, first_seg, last_seg, released2, on_seabed, tolerance, acc, f_end, C,
                n_bodies):
    """An :class:`EndMap` of these, in the order of :data:`END_FIELDS` (compiled, cached)."""
    return EndMap(local, fair, anch, anchor_pos, ends, end_row, released, end_body, rest,
                  w_first, first, first_seg, last_seg, released2, on_seabed, tolerance, acc,
                  f_end, C, n_bodies)
