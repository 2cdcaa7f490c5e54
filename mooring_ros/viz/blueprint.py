"""The Rerun layout of a mooring recording (rerun-sdk's blueprint API), sent with ``view``'s
recording and mooring_node's live stream so that the viewer opens on it, not on its automatic
grid of one series per panel.

::

    +--------------------------------+---------------------------------------------+
    |                                | [loads and motion] [diagnostics]  (tabs)    |
    |  mooring scene (3D, /world):   |  line-end tensions  (/tension: every line's |
    |  lines coloured by tension,    |                      fairlead and anchor)   |
    |  the sea surface, fairlead     |  wrench force (N)  | wrench moment (N m)    |
    |  force arrows, anchors         |  platform DOFs      (/platform: 6 DOFs)     |
    |  labelled with their lines,    |                                             |
    |  fairleads, seabed, platform   |  diagnostics tab: the /diagnostics values   |
    |           (3/5 of the width)   |  in panels of like scale (DIAGNOSTICS and   |
    |                                |  the counts), the wave elevation, the       |
    |                                |  wrench's axes                              |
    +--------------------------------+---------------------------------------------+

Force and moment have panels of their own (side by side), as have the diagnostics of each
scale: in one panel the largest (moments of 1e7 N m, thousands of solver steps) flatten the
rest. The fairlead tensions of /diagnostics are left out (the tension panel has them). The
time panel is collapsed to its play bar, on ``time_from_start``, following the newest data (a
recording opens on its end, every series whole). The entity paths are those of
:class:`~mooring_ros.viz.rerun_view.RerunLogger`.
"""
from __future__ import annotations

SCENE_SHARE = (3, 2)          # the 3D scene's and the panels' shares of the width
TABS = ("loads and motion", "diagnostics")
#: the diagnostics panels of one scale each: (title, /diagnostics keys); the other numeric
#: keys (rejections, drops, failures, the bodies' inputs) share the panel COUNTS
DIAGNOSTICS = (
    ("real-time factor, input age (s)", ("real_time_factor", "input_age")),
    ("step time (ms)", ("step_time_ms_mean", "step_time_ms_max")),
    ("solver: dt (s), accuracy", ("solver_dt", "accuracy_estimate", "accuracy_tolerance")),
    ("progress (counts, s)",
     ("ticks", "solver_steps", "messages", "sim_time")),
)
COUNTS = "rejected, dropped, failed (counts)"


def blueprint(names=None):
    """The layout; ``names`` (the line names, when known) for the tension panel's title and to
    leave the fairlead tensions out of the diagnostics."""
    import rerun.blueprint as rrb
    lines = f" of {', '.join(names)}" if names else ""
    loads = rrb.Vertical(
        rrb.TimeSeriesView(origin="/tension", name=f"line-end tensions{lines} (N)"),
        rrb.Horizontal(
            rrb.TimeSeriesView(origin="/wrench/force", name="wrench: force (N)"),
            rrb.TimeSeriesView(origin="/wrench/moment", name="wrench: moment (N m)")),
        rrb.TimeSeriesView(origin="/platform", name="platform DOFs (m, rad)"),
        name=TABS[0])
    panels = [rrb.TimeSeriesView(origin="/diagnostics", name=title,
                                 contents=[f"+ /diagnostics/{k}" for k in keys])
              for title, keys in DIAGNOSTICS]
    grouped = [k for _, keys in DIAGNOSTICS for k in keys]
    grouped += [f"fairlead_tension.{n}" for n in names or ()]
    panels.append(rrb.TimeSeriesView(origin="/diagnostics", name=COUNTS, contents=[
        "+ /diagnostics/**"] + [f"- /diagnostics/{k}" for k in grouped]))
    diagnostics = rrb.Vertical(
        rrb.Horizontal(panels[0], panels[1]),
        rrb.Horizontal(panels[2], panels[4]),
        rrb.Horizontal(panels[3],
                       rrb.TimeSeriesView(origin="/wave_elevation", name="wave elevation (m)")),
        rrb.TextDocumentView(origin="/wrench/axes", name="wrench axes"),
        row_shares=[2, 2, 2, 1], name=TABS[1])
    return rrb.Blueprint(
        rrb.Horizontal(
            rrb.Spatial3DView(origin="/world", name="mooring scene"),
            rrb.Tabs(loads, diagnostics, active_tab=0),
            column_shares=list(SCENE_SHARE)),
        rrb.TimePanel(timeline="time_from_start", state="collapsed", play_state="following"),
        collapse_panels=True)


def send_blueprint(rr, names=None) -> None:
    """Send the layout to the recording's sinks (the .rrd file or the viewer), active and as
    the default."""
    rr.send_blueprint(blueprint(names), make_active=True, make_default=True)
