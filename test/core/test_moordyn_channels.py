"""MoorDyn's OUTPUTS channels as MoorDyn-C 2.7.2 writes them in its output file
(docs/moordyn_internals.md section 0): ``simulate --channels`` against the ``.out`` file of
MoorDyn run on the same input file, the same quantity on both sides (MoorDyn's channel, not its
API's ``GetLineFairTen``)."""
from pathlib import Path

import numpy as np

from mooring_ros.io.results import read_csv
from support import cli_main
from support.moordyn_runner import run_moordyn_out

CASES = Path(__file__).resolve().parents[1] / "moordyn_cases"

# The 52 m chain of docs/moordyn_internals.md: 100 kg/m, d 0.1 m, EA 5e7 N, 20 segments, the
# anchor on the seabed at (0, 0, -50), a Vessel point at (30, 0, -10).
CHAIN = """--------------------- MoorDyn Input File ------------------------------------
A 52 m chain from an anchor on the seabed to a Vessel point. mooring_ros test case.
----------------------- LINE TYPES ------------------------------------------
TypeName   Diam    Mass/m    EA        BA/-zeta   EI    Cd     Ca    CdAx   CaAx
(name)     (m)     (kg/m)    (N)       (N-s/-)   (N-m^2) (-)   (-)   (-)    (-)
chain      0.1     100.0     5.0e7     -0.8       0     1.2    1.0   0.4    0.0
---------------------- POINTS --------------------------------
ID  Attachment  X       Y    Z       Mass    Volume  CdA   Ca
(#)   (-)      (m)     (m)  (m)     (kg)    (m^3)   (m^2) (-)
1    Fixed     0.0     0.0  -50.0   0       0       0     0
2    Vessel    30.0    0.0  -10.0   0       0       0     0
---------------------- LINES --------------------------------------
ID  LineType   AttachA  AttachB  UnstrLen  NumSegs  Outputs
(#)  (name)     (#)      (#)      (m)       (-)      (-)
1    chain      1        2        52.0      20       -
---------------------- OPTIONS -----------------------------------------
0.0005    dtM
RK4       tScheme
9.81      g
1025      rho
50        WtrDpth
3e6       kBot
3e5       cBot
1         ICgenDynamic
300       TmaxIC
1e-3      threshIC
5         CdScaleIC
1.0       dtIC
------------------------- OUTPUTS -----------------------------------------
FAIRTEN1
ANCHTEN1
LINE1TENB
LINE1TENA
LINE1N19T
LINE1N1T
LINE1NBT
LINE1NAT
LINE1N20T
POINT2T
POINT1T
------------------------- need this line ----------------------------------
"""


def _held(points):
    x = np.asarray(points, dtype=float)
    return lambda t: (x, np.zeros_like(x))


def _ours(tmp_path, dat, duration):
    out, ch = tmp_path / "sim.csv", tmp_path / "ch.csv"
    assert cli_main("simulate", str(dat), "--duration", str(duration), "--output-dt", "0.05",
                    "--output", str(out), "--channels", str(ch), "--quiet") == 0
    return read_csv(ch)


def test_end_node_tensions_are_moordyn_output_file_channels(tmp_path):
    """The 52 m chain held still for 2 s: FAIRTEN1 = LINE1TENB = LINE1NBT = LINE1N20T =
    POINT2T (|Fnet| of the end node: the end segment's tension plus the node's half-segment wet
    weight), ANCHTEN1 = LINE1TENA = LINE1NAT, interior LINE1N19T/N1T (mean of the adjacent
    segments) and POINT1T (a fixed point: 0) within 1 % of MoorDyn-C's .out at 2 s (measured:
    FAIRTEN 53,373 N vs 53,386 N, -0.02 %; the end segment alone would be 52,263 N, -2.1 %;
    MoorDyn's start-up stops at threshIC 1e-3 here, to 1e-5 it gives 53,355 N)."""
    dat = tmp_path / "chain52.dat"
    dat.write_text(CHAIN)
    times = np.round(np.arange(41) * 0.05, 10)
    names, md = run_moordyn_out(dat, _held([[30.0, 0.0, -10.0]]), times, tmp_path / "md")
    head, ours = _ours(tmp_path, dat, 2.0)
    assert head == names
    last = md[-1]
    np.testing.assert_allclose(ours[-1, 1:-1], last[1:-1], rtol=0.01)
    assert ours[-1, -1] == 0.0 and last[-1] == 0.0               # POINT1T: fixed
    fair = ours[-1, 1]
    assert np.all(ours[-1, [3, 7, 9, 10]] == fair)               # TENB = NBT = N20T = POINT2T
    assert ours[-1, 2] == ours[-1, 4] == ours[-1, 8]             # ANCHTEN = TENA = NAT
    # not the end segment's tension (MoorDyn's API value, our fairlead_line_tension)
    from mooring_ros.core import config
    from mooring_ros.core.system import MooringSystem
    from mooring_ros.core.kinematics import Pose
    out = MooringSystem(config.load(dat)).step(0.0, Pose())
    assert fair > 1.015 * out.fairlead_line_tension[0]


def test_three_fairleads_tensions_match_moordyn_output_file(tmp_path):
    """three_fairleads.dat held at its input positions for 2 s: FAIRTEN1..3, ANCHTEN1..3,
    POINT1PX and LINE1N20T within 1 % of MoorDyn-C's .out (measured: FAIRTEN1 336,522 N vs
    336,450 N, +0.02 %; ANCHTEN1 +0.2 %)."""
    dat = CASES / "three_fairleads.dat"
    fl = [[40.0, 0.0, -15.0], [-20.0, 34.641, -15.0], [-20.0, -34.641, -15.0]]
    times = np.round(np.arange(41) * 0.05, 10)
    names, md = run_moordyn_out(dat, _held(fl), times, tmp_path / "md")
    head, ours = _ours(tmp_path, dat, 2.0)
    assert head == names
    np.testing.assert_allclose(ours[-1, 1:], md[-1, 1:], rtol=0.01)


V2 = ["P2FX", "POINT2FZ", "POINT2VX", "POINT2T", "LINE1NAPX", "LINE1NBPZ", "L1N5PX",
      "LINE1N10PZ", "LINE1N10VX", "LINE1N10VZ", "LINE1N10FX", "LINE1N10FZ", "LINE1N10T",
      "LINE1N20FX", "LINE1N20FZ"]


def test_moordyn_v2_channel_set_matches_moordyn_output_file(tmp_path, caplog):
    """The 52 m chain's Vessel point surging 0.5 m (4 s period, a 1 s ramp; MoorDyn fed the
    same motion every 0.01 s, the chord to the next sample, so that its path is continuous):
    MoorDyn v2's point forces and velocity (``P<n>F*``, ``POINT<n>V*``), end nodes by letter
    (``LINE<n>NAP*``, ``NBP*``), node positions, velocities and net forces and the interior node
    tension against MoorDyn-C's .out over 2-4 s. Measured (largest difference / largest
    magnitude): P2FX 115 / 20,080 N, POINT2FZ 383 / 56,260 N, LINE1N10T 287 / 36,340 N, node
    positions 1.8 mm, node 10 velocity 0.016 / 0.59 m/s, node 10 net force (m a: a small
    difference of its adjacent tensions) 34 / 654 N; asserted 1 cm, 1 %, 3 % and 6 % of the
    largest magnitude. ``CON<n>F*`` (MoorDyn-F's name) is the same channel; a name MoorDyn's
    parser takes that is not supported here (``ROD1PZ``, ``LINE1N3AX``) is warned about by name
    and skipped."""
    from mooring_ros.io.motion import Harmonic, HarmonicMotion
    dat = tmp_path / "chain52.dat"
    outputs = CHAIN.split("------------------------- OUTPUTS")[0]
    dat.write_text(outputs + "------------------------- OUTPUTS -------------------------\n"
                   + "\n".join(V2) + "\n------------------------- need this line -------\n")
    motion = HarmonicMotion([Harmonic("surge", 0.5, 4.0)], ramp=1.0)

    dt = 0.01

    def coupled(t):           # the chord to the next sample: MoorDyn's path is continuous
        x0, x1 = motion.coordinates(t)[0][0], motion.coordinates(t + dt)[0][0]
        return np.array([[30.0 + x0, 0.0, -10.0]]), np.array([[(x1 - x0) / dt, 0.0, 0.0]])
    times = np.round(np.arange(401) * dt, 10)
    names, md = run_moordyn_out(dat, coupled, times, tmp_path / "md")
    out, ch = tmp_path / "sim.csv", tmp_path / "ch.csv"
    assert cli_main("simulate", dat, "--duration", "4", "--output-dt", dt, "--harmonic",
                    "surge", "0.5", "4", "--ramp", "1", "--output", out, "--channels", ch,
                    "--channel-names", "+CON2FX,ROD1PZ,LINE1N3AX", "--quiet") == 0
    head, ours = read_csv(ch)
    assert head == names + ["CON2FX"]
    assert "'ROD1PZ' is not supported" in caplog.text and "'LINE1N3AX'" in caplog.text
    late = times >= 2.0
    for i, n in enumerate(names[1:], start=1):
        a, b = ours[late, i], md[late, i]
        scale = np.abs(b).max()
        if n[-2] == "P":
            tol = 0.01                                   # m
        elif n[-2] == "V":
            tol = 0.03 * scale
        elif n.startswith("LINE1N10F"):
            tol = 0.06 * scale       # m a of an interior node: a small difference of tensions
        else:
            tol = 0.01 * scale
        assert np.abs(a - b).max() <= tol, (n, np.abs(a - b).max(), scale)
    np.testing.assert_array_equal(ours[:, -1], ours[:, 1])          # CON2FX = P2FX
