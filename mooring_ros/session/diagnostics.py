"""What a session reports on /diagnostics: a level, a message and the values.

The values (strings and integers, by key) are the simulated time, the real-time factor, the step
times since the last report, the solver's counters and accuracy, the rejected inputs by kind,
the last fairlead tensions, line failures, dropped inputs and, with several bodies, each one's
inputs. The level is ``OK``, ``WARN`` (rejections, failures, an unmet tolerance, a body waited
for, a stall: inputs arrive but no output goes out for ``input_timeout``), ``ERROR`` (once, in
the report after a divergence) or ``STALE`` (no input for ``input_timeout``); the ROS layer
encodes it as diagnostic_msgs/DiagnosticStatus.
"""
from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

# the levels of diagnostic_msgs/DiagnosticStatus
OK, WARN, ERROR, STALE = 0, 1, 2, 3


@dataclass(frozen=True)
class Report:
    level: int
    message: str
    values: dict


def report(session) -> Report:
    """The status of ``session`` (see the module doc); starts the step times and the
    real-time factor's window anew, and reports a divergence's error once."""
    now = time.monotonic()
    w0, s0 = session.rtf_window
    st = session.system.time
    if s0 is not None and st is not None and now > w0:
        session.rtf = (st - s0) / (now - w0)
    session.rtf_window = (now, st)
    steps = session.step_times
    session.step_times = []
    values = {"sim_time": f"{st:.6f}" if st is not None else "none",
              "real_time_factor": f"{session.rtf:.3f}",
              "step_time_ms_mean": f"{1e3 * np.mean(steps):.3f}" if steps else "nan",
              "step_time_ms_max": f"{1e3 * np.max(steps):.3f}" if steps else "nan",
              "ticks": session.ticks, "solver_steps": session.system.steps,
              "solver_dt": f"{session.system.dt:.4g}",
              "solver_scheme": str(getattr(session.system, "scheme", "") or "-"),
              "accuracy_estimate": f"{session.system.error_estimate:.3g}",
              "accuracy_tolerance": f"{session.system.tolerance:g}",
              "accuracy_exceeded": session.system.accuracy_exceeded}
    for k, v in session.counters.counts.items():
        values[f"rejected.{k}"] = v
    if session.last_out is not None:
        for n, v in zip(session.names, session.last_out.fairlead_tension):
            values[f"fairlead_tension.{n}"] = f"{v:.6g}"
        uplift = [n for n, u in zip(session.names, session.last_out.anchor_uplift) if u]
        if uplift:
            values["anchor_uplift"] = ",".join(uplift)
    values["line_failures"] = len(session.failures)
    for i, e in enumerate(session.failures):
        values[f"line_failure.{i + 1}"] = e
    values["dropped_inputs"] = session.dropped
    waiting = session.waiting_bodies()
    if session.others.names:
        for b in session.others.names:
            last = session.others.last(b)
            key = "point" if b in session.points else "body"
            values[f"{key}.{b}.inputs"] = session.others.received[b]
            values[f"{key}.{b}.last_input"] = f"{last.t:.6f}" if last is not None else "none"
        values["waiting_for_bodies"] = ",".join(waiting)
        values["waiting_inputs"] = len(session.pending)
    age = None if session.last_input_at is None else session.clock() - session.last_input_at
    values["input_age"] = f"{age:.3f}" if age is not None else "none"
    timeout = session.p["input_timeout"]
    level, message = OK, session.status_message
    stall = _stall(session, timeout, age)
    if session.errors:                        # ERROR once, for the report after a divergence
        level, message = ERROR, session.errors[-1]
        session.errors = []
    elif timeout > 0 and age is not None and age > timeout:
        level = STALE
        message = f"stale: no platform motion for {age:.1f} s (input_timeout {timeout:g} s)"
    elif waiting and (session.last_pose is not None or session.ticks):
        level = WARN
        topic = "odom" if session.p["input"] == "odometry" else "pose"
        message = ("waiting for platform motion of " + ", ".join(
            f"{session.what(b)} ({b}/{topic})" for b in waiting) + ": the first body's inputs "
            "are not answered until every body and coupled point has one at their stamp")
    elif stall is not None:
        level = WARN
        message = (f"stalled: inputs arrive but no output for {stall:.1f} s (input_timeout "
                   f"{timeout:g} s)")
        values["output_age"] = f"{stall:.3f}"
    elif any(session.counters.counts.values()) or session.dropped or session.failures:
        level = WARN
        if session.failures:
            message = f"line failure: {session.failures[-1]}"
    if session.system.accuracy_exceeded > session._exceeded_seen and level in (OK, WARN):
        # the step control could not meet solver.tolerance (a fixed dt, or the finest step)
        level = WARN
        message = (f"{message}; accuracy: error estimate {session.system.error_estimate:.3g} "
                   f"above solver.tolerance {session.system.tolerance:g} in "
                   f"{session.system.accuracy_exceeded - session._exceeded_seen} checks")
    session._exceeded_seen = session.system.accuracy_exceeded
    return Report(level, message, values)


def _stall(session, timeout: float, age: float | None) -> float | None:
    """Seconds without an output while inputs arrive (issue 26 item 9), if more than
    ``timeout`` (0: never), else None."""
    if not timeout > 0 or age is None or age > timeout:
        return None
    since = session.output_at if session.output_at is not None else session.first_input_at
    if since is None or session.last_input_at <= since:
        return None
    quiet = session.clock() - since
    return quiet if quiet > timeout else None
