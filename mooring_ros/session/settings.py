"""The settings of a session: the node's parameters (``mooring_node``), which ``replay`` fills
with its own values; and the kinds of rejected input counted on /diagnostics.

``PARAMS`` is ``{name: (default, description)}``; the ROS layer declares, coerces and checks
them (``mooring_ros.ros.pipeline.check_parameters``); a :class:`~.session.Session` takes the
checked values.
"""
from __future__ import annotations

REJECT_KINDS = ("non_finite", "bad_quaternion", "bad_stamp", "wrong_frame", "stamp_backwards",
                "stamp_ahead", "stamp_gap", "missing_twist", "tearing_pose", "below_seabed",
                "above_water",
                "implausible_speed", "implausible_acceleration", "solver_diverged",
                "missing_body_input")


PARAMS = {
    # name: (default, description)
    "config": ("", "mooring YAML path, or the name of a shipped config (required)"),
    "input": ("odometry", "odometry (nav_msgs/Odometry on platform/odom) or pose_twist "
                          "(PoseStamped on platform/pose + TwistStamped on platform/twist)"),
    "world_frame": ("world", "frame id of the world (REP-103, z up, still water level at 0)"),
    "platform_frame": ("platform", "frame id of the platform body"),
    "tick": ("input", "input: advance exactly to each input stamp and answer it; "
                      "timer: advance at `rate` Hz on the node clock from the latest input"),
    "rate": (20.0, "timer tick rate, Hz"),
    "mode": ("", "dynamic or quasi-static ('' = the config's solver.mode)"),
    "integrator": ("", "central_difference, rkn, abm, rk4 or generalized_alpha "
                       "('' = the config's)"),
    "start_up": ("", "equilibrium, relaxation or unrelaxed: how the lines start (at the first "
                     "input and after a reset or a restart; '' = the config's start_up.method)"),
    "dt": (None, "internal solver step, s (unset = the config's solver.dt; 0 = automatic, "
                 "from 0.8 of the stable limit, as solver.dt 0 and simulate --dt 0)"),
    "substeps": (0, "at least this many integrator steps per tick (0 = as many as dt needs)"),
    "publish_every": (1, "publish outputs every N-th tick"),
    "markers_every": (5, "publish mooring/markers every N-th published tick (building them "
                         "costs more than the solver step; RViz needs no 100 Hz)"),
    "qos_depth": (100, "history depth of every publisher and subscription"),
    "qos_reliability": ("reliable", "reliable or best_effort"),
    "wrench_axes": ("platform", "platform: wrench in platform axes (frame platform_frame); "
                                "world: world-aligned axes (frame world_frame); the moment is "
                                "about the platform origin in both"),
    "input_timeout": (2.0, "/diagnostics says STALE after this long without any input (s, wall "
                           "clock; 0 = never)"),
    "max_stamp_gap": (1.0, "an input stamp further than this from the last accepted one (s): "
                           "back, a clock reset, and ahead, a pause in the inputs, restart from "
                           "static equilibrium; ahead of the node's clock and of the wall time "
                           "since that input by more, it is refused (stamp_ahead) unless the "
                           "next input goes on from it"),
    "quaternion_tolerance": (0.01, "largest accepted | |q| - 1 | of an input orientation"),
    "twist_timeout": (0.1, "pose_twist: a twist older than this (s) than its pose is missing"),
    "breaking_strain": (0.05, "reject poses that would stretch a line taut beyond this strain; "
                              "a tension beyond EA times it is a solver divergence"),
    "max_fairlead_speed": (20.0, "reject an input whose implied fairlead speed (m/s) is beyond "
                                 "this: its twist, or the mean speed from the previous input"),
    "max_fairlead_acceleration": (200.0, "reject an input whose implied fairlead acceleration "
                                         "(m/s^2) along the solver's path from the previous "
                                         "input is beyond this"),
    "max_fairlead_height": (30.0, "reject an input that puts a fairlead higher than this above "
                                  "the still water level, m (below the seabed is always "
                                  "rejected)"),
    "tension_color_max": (0.0, "tension at the red end of the marker colours, N (0 = twice the "
                               "largest static fairlead tension)"),
    "gc": ("default", "Python's garbage collector: default (Python's own, which may pause "
                      "any tick) or between_ticks (after start-up the heap is frozen and "
                      "automatic collection off; the young objects are collected after each "
                      "tick's outputs, the rest with each /diagnostics report)"),
    "cpu_affinity": (None, "pin the node's process to these CPUs: a CPU number (1), a list "
                           "([0, 1]) or a string ('0,1'); unset = any"),
    "record_path": ("", "record the run to this rosbag2 (MCAP) directory ('' = off)"),
    "rerun": ("", "log live to Rerun: '' = off, 'spawn' (a local viewer), 'connect' (a viewer "
                  "already running on this machine) or a .rrd file path"),
}

# Which parameters a running node takes (issue 26 item 7): each parameter of PARAMS is in one
# of these, once. RUNTIME: applied from the next input or tick (limits, output choices);
# RESTART: fixed at start-up, by what it sets up (a change is refused: "needs a restart").
RUNTIME = ("wrench_axes", "input_timeout", "max_stamp_gap", "quaternion_tolerance",
           "twist_timeout", "breaking_strain", "max_fairlead_speed", "max_fairlead_acceleration",
           "max_fairlead_height", "substeps", "publish_every", "markers_every",
           "tension_color_max")
RESTART = {
    "config": "the config: the mooring system is built from it at start-up",
    "input": "the input: its topics are subscribed at start-up",
    "world_frame": "a frame id: the inputs' checks and the outputs are set up with it",
    "platform_frame": "a frame id: the inputs' checks and the outputs are set up with it",
    "tick": "the tick: the timer (or none) is made at start-up",
    "rate": "the tick: the timer's period is set at start-up",
    "mode": "the solver: built at start-up",
    "integrator": "the solver: built at start-up",
    "dt": "the solver: its step is checked and set at start-up",
    "start_up": "the solver: its start-up is set when it is built",
    "qos_depth": "QoS: the publishers and subscriptions are made with it at start-up",
    "qos_reliability": "QoS: the publishers and subscriptions are made with it at start-up",
    "gc": "the process: the collector is set up at start-up",
    "cpu_affinity": "the process: pinned at start-up",
    "record_path": "the recorder: opened at start-up",
    "rerun": "the Rerun logger: started at start-up",
}


def when(name: str) -> str:
    """'runtime' or 'start-up': when parameter ``name`` takes effect."""
    return "runtime" if name in RUNTIME else "start-up"


def defaults(**changes) -> dict:
    """Every setting at its default, then ``changes``."""
    out = {k: v for k, (v, _) in PARAMS.items()}
    out.update(changes)
    return out
