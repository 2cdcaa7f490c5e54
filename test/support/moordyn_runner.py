"""Run MoorDyn (PyPI ``moordyn``, a test and benchmark dependency) as the reference code of the
cross-code tests, the benchmark (bench/run.py) and the validation report: on the input that
:func:`mooring_ros.io.moordyn_export.moordyn_input` writes for a config (:func:`run_moordyn`)
or on a MoorDyn input file as it is (:func:`run_moordyn_file`)."""
from __future__ import annotations

import contextlib
import os

from mooring_ros.core.config import MooringConfig
from mooring_ros.io.moordyn_export import moordyn_input


@contextlib.contextmanager
def quiet_stdout():
    """Send the C library's console chatter (MoorDyn writes to fd 1) to /dev/null."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    saved = os.dup(1)
    try:
        os.dup2(devnull, 1)
        yield
    finally:
        os.dup2(saved, 1)
        os.close(saved)
        os.close(devnull)


def run_moordyn(cfg: MooringConfig, motion, times, dt: float, scheme: str = "RK4",
                workdir=None, friction: float = 0.0, tmax_ic: float = 20.0, sea=None,
                per_line: bool = False, thresh_ic: float | None = None,
                as_driver: bool = False, continuous: bool = False):
    """Drive MoorDyn (PyPI ``moordyn``, a test and benchmark dependency) through ``motion``.

    With ``sea`` (a :class:`~mooring_ros.core.waves.Sea`, sea time zero at ``times[0]``) MoorDyn
    runs with ``WaveKin 1``: before each coupling step the fluid velocity and acceleration of
    the sea at the middle of the step are set at MoorDyn's own node positions
    (``ExternalWaveKinSet``), which it holds over the step. With ``per_line`` the force array
    is (n, lines, 3): the force of each line on its coupled fairlead point.

    Returns ``(fairlead_tension (n, lines), force on the platform (n, 3), wall seconds of the
    stepping alone)``. MoorDyn's console chatter is sent to /dev/null.

    By default each step ``Step(x, v, t0, dt)`` is given the fairleads' position and velocity
    at its END and the tension is the API's end-segment value (``GetLineFairTen``). With
    ``as_driver`` MoorDyn is driven as its drivers drive it: ``Step`` takes the state at the
    START of the step (MoorDyn-C moves the coupled points as x + v tau within it), and the
    tension is its output file's ``FAIRTEN``: the magnitude of the net force on the end node
    (``|GetLineNodeForce(l, N)|``, docs/moordyn_internals.md section 0). With ``continuous``
    too, the velocity given is the step's secant, (x(t1) - x(t0)) / dt, so that MoorDyn's
    extrapolation ends on the motion's next position: a continuous path (the velocity at the
    step's start, as MoorDyn's drivers give it, misses it by about a dt^2 / 2, and MoorDyn's
    coupled point jumps back at the next step: docs/validation.md section 4a).
    """
    import os
    import tempfile
    import time

    import moordyn
    import numpy as np

    from mooring_ros.core.kinematics import fairlead_kinematics

    body = np.array([ln.fairlead for ln in cfg.lines], dtype=float)
    pose, twist = motion(float(times[0]))
    fl, vel, _ = fairlead_kinematics(pose, twist, body)
    folder = workdir or tempfile.mkdtemp(prefix="moordyn_")
    path = os.path.join(folder, f"{cfg.name}.txt")
    with open(path, "w") as f:
        f.write(moordyn_input(cfg, fl, dt, scheme, friction=friction, tmax_ic=tmax_ic,
                              wave_kin=1 if sea is not None else 0, thresh_ic=thresh_ic))
    with quiet_stdout():
        system = moordyn.Create(path)
        moordyn.SetVerbosity(system, moordyn.LEVEL_NONE)
        # zero velocity: MoorDyn moves coupled points with it while finding its initial state
        moordyn.Init(system, fl.ravel().tolist(), [0.0] * fl.size)
        if sea is not None:
            moordyn.ExternalWaveKinInit(system)
        lines = [moordyn.GetLine(system, j + 1) for j in range(len(cfg.lines))]

        def fairten():
            if as_driver:
                return [float(np.linalg.norm(moordyn.GetLineNodeForce(ln, moordyn.GetLineN(ln))))
                        for ln in lines]
            return [moordyn.GetLineFairTen(ln) for ln in lines]
        ten = [fairten()]
        force = [np.zeros((len(cfg.lines), 3)) if per_line else np.zeros(3)]
        wall = 0.0
        for t0, t1 in zip(times[:-1], times[1:]):
            pose, twist = motion(float(t0 if as_driver else t1))
            fl, vel, _ = fairlead_kinematics(pose, twist, body)
            if as_driver and continuous:
                ahead, _, _ = fairlead_kinematics(*motion(float(t1)), body)
                vel = (ahead - fl) / float(t1 - t0)
            start = time.perf_counter()
            if sea is not None:
                X = np.asarray(moordyn.ExternalWaveKinGetCoordinates(system), dtype=float)
                kin = sea.kinematics(X, 0.5 * float(t0 + t1) - float(times[0]))
                moordyn.ExternalWaveKinSet(system, kin.u.tolist(), kin.a.tolist(), float(t0))
            F = moordyn.Step(system, fl.ravel().tolist(), vel.ravel().tolist(), float(t0),
                             float(t1 - t0))
            wall += time.perf_counter() - start
            ten.append(fairten())
            F = np.asarray(F).reshape(-1, 3)
            force.append(F if per_line else F.sum(axis=0))
        moordyn.Close(system)
    force[0] = force[1] if len(force) > 1 else force[0]
    return np.array(ten), np.array(force), wall


def run_moordyn_file(path, coupled, times, n_lines: int, free_points: dict | None = None,
                     net: bool = False):
    """Run MoorDyn (PyPI ``moordyn``) on the input file ``path`` as it is.

    ``coupled(t)`` returns the world positions and velocities ((K, 3) each) of the file's
    coupled degrees of freedom (its Coupled/Vessel points, in ID order). Returns the end-B
    and end-A tension of every line, ``(n, n_lines)`` each, at ``times`` (the first row after
    MoorDyn's own initial-condition solve): the end segments' tensions of its API
    (``GetLineFairTen``, ``|GetLineNodeTen(l, 0)|``), or with ``net`` its output file's FAIRTEN
    and ANCHTEN (the net force on the end node, ``|GetLineNodeForce(l, N | 0)|``). ``free_points``, a dict, gets
    MoorDyn's free point positions after that solve (``point<ID>``: xyz).
    """
    import moordyn
    import numpy as np

    with quiet_stdout():
        system = moordyn.Create(str(path))
        moordyn.SetVerbosity(system, moordyn.LEVEL_NONE)
        x, _ = coupled(float(times[0]))
        moordyn.Init(system, np.ravel(x).tolist(), [0.0] * np.size(x))
        lines = [moordyn.GetLine(system, j + 1) for j in range(n_lines)]
        if free_points is not None:
            for i in range(moordyn.GetNumberPoints(system)):
                pt = moordyn.GetPoint(system, i + 1)
                if moordyn.GetPointType(pt) == moordyn.POINT_TYPE_FREE:
                    free_points[f"point{i + 1}"] = np.array(moordyn.GetPointPos(pt))

        def tensions():
            if net:
                return ([float(np.linalg.norm(moordyn.GetLineNodeForce(
                            ln, moordyn.GetLineN(ln)))) for ln in lines],
                        [float(np.linalg.norm(moordyn.GetLineNodeForce(ln, 0)))
                         for ln in lines])
            return ([moordyn.GetLineFairTen(ln) for ln in lines],
                    [float(np.linalg.norm(moordyn.GetLineNodeTen(ln, 0))) for ln in lines])

        fair, anch = [], []
        f, a = tensions()
        fair.append(f)
        anch.append(a)
        for t0, t1 in zip(times[:-1], times[1:]):
            x, v = coupled(float(t1))
            moordyn.Step(system, np.ravel(x).tolist(), np.ravel(v).tolist(), float(t0),
                         float(t1 - t0))
            f, a = tensions()
            fair.append(f)
            anch.append(a)
        moordyn.Close(system)
    return np.array(fair), np.array(anch)


def run_moordyn_out(path, coupled, times, workdir):
    """Run MoorDyn (PyPI ``moordyn``) on a copy of the input file ``path`` in ``workdir`` and
    return its OUTPUT FILE as MoorDyn writes it: ``(names, rows)``, the channel names of the
    header (``Time`` first) and the (n, channels) values, one row per coupling step from
    ``times[0]`` (the row MoorDyn writes after its initial-condition solve). ``coupled(t)``
    returns the positions and velocities of the file's coupled degrees of freedom in MoorDyn's
    order; each step is fed the values at its start (MoorDyn extrapolates x + v tau in it)."""
    import shutil
    from pathlib import Path

    import moordyn
    import numpy as np

    work = Path(workdir)
    work.mkdir(parents=True, exist_ok=True)
    copy = work / Path(path).name
    shutil.copyfile(path, copy)
    with quiet_stdout():
        system = moordyn.Create(str(copy))
        moordyn.SetVerbosity(system, moordyn.LEVEL_NONE)
        x, v = coupled(float(times[0]))
        moordyn.Init(system, np.ravel(x).tolist(), np.ravel(v).tolist())
        for t0, t1 in zip(times[:-1], times[1:]):
            x, v = coupled(float(t0))
            moordyn.Step(system, np.ravel(x).tolist(), np.ravel(v).tolist(), float(t0),
                         float(t1 - t0))
        moordyn.Close(system)
    text = copy.with_suffix(".out").read_text().splitlines()
    names = text[0].split()
    rows = np.array([[float(x) for x in ln.split()] for ln in text[2:] if ln.strip()])
    return names, rows


def probe_moordyn(path, duration: float, dtc: float, probe):
    """MoorDyn on the input file ``path`` (MoorDyn writes its .out files next to it: give a
    copy) with no coupled input, stepped by ``dtc`` for ``duration`` s; ``probe(moordyn,
    system)`` after every step returns the row kept: the rows as an array."""
    import moordyn
    import numpy as np

    with quiet_stdout():
        system = moordyn.Create(str(path))
        moordyn.SetVerbosity(system, moordyn.LEVEL_NONE)
        n = moordyn.NCoupledDOF(system)
        moordyn.Init(system, [0.0] * n, [0.0] * n)
        rows, t = [], 0.0
        for _ in range(int(round(duration / dtc))):
            moordyn.Step(system, [0.0] * n, [0.0] * n, t, dtc)
            t += dtc
            rows.append(probe(moordyn, system))
        moordyn.Close(system)
    return np.array(rows)
