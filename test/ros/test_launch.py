"""launch/demo.launch.py starts the graph of ``mooring_demo``: the same nodes, parameters and
loopback settings (the ``launch`` package is not installable here, so the file is read with
ast, and the functions it calls are run as the launch would run them: with strings)."""
import ast
import csv
import re

import pytest
import yaml

from mooring_ros.ros import demo
from mooring_ros.ros.params import coerce_all
from support import ROOT

LAUNCH = ROOT / "launch" / "demo.launch.py"


def _calls(tree, name):
    return [n for n in ast.walk(tree) if isinstance(n, ast.Call)
            and getattr(n.func, "id", getattr(n.func, "attr", None)) == name]


def _kw(call, key):
    return next(k.value for k in call.keywords if k.arg == key)


def test_launch_file_builds_its_nodes_and_arguments_from_the_demo():
    tree = ast.parse(LAUNCH.read_text(), filename=str(LAUNCH))
    funcs = {f.name: f for f in tree.body if isinstance(f, ast.FunctionDef)}
    assert "generate_launch_description" in funcs
    imports = {(n.module, a.name) for n in ast.walk(tree) if isinstance(n, ast.ImportFrom)
               for a in n.names}
    for name in ("launch_arguments", "launch_graph", "loopback_env", "LOOPBACK_KEYS"):
        assert ("mooring_ros.ros.demo", name) in imports, name
    # only launch, launch_ros and the package itself are imported
    assert {m.split(".")[0] for m, _ in imports} == {"launch", "launch_ros", "mooring_ros"}
    assert not [n for n in ast.walk(tree) if isinstance(n, ast.Import)]
    # one Node per (executable, parameters) of launch_graph, all of this package
    (node,) = _calls(tree, "Node")
    assert ast.literal_eval(_kw(node, "package")) == "mooring_ros"
    comp = next(n for n in ast.walk(funcs["_nodes"]) if isinstance(n, ast.ListComp))
    assert comp.elt is node
    (gen,) = comp.generators
    assert [e.id for e in gen.target.elts] == ["executable", "params"]
    assert gen.iter.func.id == "launch_graph"
    assert _kw(node, "executable").id == "executable" and _kw(node, "name").id == "executable"
    assert [e.id for e in _kw(node, "parameters").elts] == ["params"]
    # the launch-argument values handed to launch_graph are those of every declared argument
    (declare,) = _calls(tree, "DeclareLaunchArgument")
    assert _kw(declare, "default_value").id == "default"
    assert [c.func.id for c in _calls(funcs["_nodes"], "launch_arguments")] == \
        ["launch_arguments"]
    (opaque,) = _calls(tree, "OpaqueFunction")
    assert _kw(opaque, "function").id == "_nodes"
    # ROS on loopback as in mooring_demo: every LOOPBACK_KEYS variable set from loopback_env()
    (setenv,) = _calls(tree, "SetEnvironmentVariable")
    key, value = setenv.args
    assert key.id == "key" and value.value.id == "env" and value.slice.id == "key"
    loop = next(n for n in ast.walk(funcs["generate_launch_description"])
                if isinstance(n, ast.ListComp) and n.elt is setenv)
    assert loop.generators[0].iter.id == "LOOPBACK_KEYS"
    compile(LAUNCH.read_text(), str(LAUNCH), "exec")


def _launch_values(**changes):
    """The launch arguments as the launch hands them over: their default strings."""
    values = {name: default for name, default, _ in demo.launch_arguments()}
    values.update({k: str(v) for k, v in changes.items()})
    return values


def test_launch_arguments_are_the_demo_options_with_their_defaults():
    args = {name: default for name, default, _ in demo.launch_arguments()}
    opts = set(vars(demo.parser().parse_args([])))
    assert set(args) == opts
    assert args["motion"] == "floating" and args["hs"] == "3.0" and args["tp"] == "10.0"
    assert args["gust_time"] == "" and args["gust_thrust"] == "800000.0"


def test_launch_graph_is_the_closed_loop_of_the_demo(tmp_path):
    log = tmp_path / "demo_run.csv"
    nodes = demo.launch_graph(_launch_values(log=log))
    assert [n for n, _ in nodes] == ["mooring_node", "floating_platform"]
    mooring, platform = (p for _, p in nodes)
    config = tmp_path / "demo_config.yaml"
    gust = tmp_path / "demo_gust.csv"
    assert mooring == {"config": str(config), "use_sim_time": True, "wrench_axes": "world"}
    assert platform == {"platform": "oc4_semisubmersible", "config": str(config),
                        "publish_clock": True, "real_time_factor": 1.0, "duration": 200.0,
                        "external_force_csv": str(gust),
                        "log_csv": str(tmp_path / "demo_platform.csv")}
    # the README's demo: JONSWAP Hs 3 m, Tp 10 s, seed 1, 20 s ramp on the lines and the
    # platform alike; 800 kN at 90 m from half the run (100 s), rising over 1 s
    waves = yaml.safe_load(config.read_text())["environment"]["waves"]
    assert waves == {"type": "jonswap", "hs": 3.0, "tp": 10.0, "seed": 1, "ramp": 20.0}
    rows = list(csv.reader(gust.open()))
    assert rows[0] == ["time", "force_x", "force_y", "force_z", "moment_x", "moment_y",
                       "moment_z"]
    t = [float(r[0]) for r in rows[1:]]
    fx = [float(r[1]) for r in rows[1:]]
    my = [float(r[5]) for r in rows[1:]]
    assert t == [0.0, 100.0, 101.0] and fx == [0.0, 0.0, 8e5] and my == [0.0, 0.0, 8e5 * 90.0]
    # and the very graph mooring_demo starts with the same options
    assert demo.graph(demo.parse(["--log", str(log)])) == nodes


def test_launch_graph_with_options_and_the_prescribed_graph(tmp_path):
    log = str(tmp_path / "run.csv")
    nodes = demo.launch_graph(_launch_values(log=log, duration=60, gust_time=10,
                                             real_time_factor=0, record=tmp_path / "bag"))
    assert nodes == demo.graph(demo.parse(["--log", log, "--duration", "60", "--gust-time",
                                           "10", "--real-time-factor", "0", "--record",
                                           str(tmp_path / "bag")]))
    assert nodes[0][1]["record_path"] == str(tmp_path / "bag")
    assert nodes[1][1]["real_time_factor"] == 0.0 and nodes[1][1]["duration"] == 60.0
    prescribed = demo.launch_graph(_launch_values(log=log, motion="prescribed"))
    assert prescribed == [
        ("mooring_node", {"config": "oc4_semisubmersible", "use_sim_time": True,
                          "wrench_axes": "world"}),
        ("platform_motion", {"publish_clock": True, "rate": 20.0, "real_time_factor": 1.0,
                             "ramp": 20.0, "duration": 200.0,
                             "harmonics": ["surge 5 100", "surge 0.5 8", "heave 3 17.5"]})]


@pytest.mark.parametrize("changes, message", [
    ({"hs": "-1"}, "--hs: must be a finite number >= 0, got -1.0"),
    ({"motion": "sideways"}, "argument --motion: invalid choice: 'sideways'"),
    ({"duration": "abc"}, "argument --duration: invalid float value: 'abc'"),
])
def test_bad_launch_argument_names_option_and_value(tmp_path, changes, message):
    with pytest.raises(ValueError, match=re.escape(message)):
        demo.launch_graph(_launch_values(log=tmp_path / "x.csv", **changes))


@pytest.mark.parametrize("motion", ["floating", "prescribed"])
def test_launched_parameters_are_declared_by_the_nodes(tmp_path, motion):
    """Every parameter the launch passes is one its node declares, of the declared kind, and
    each executable is the console script of the module mooring_demo runs."""
    import importlib
    scripts = dict(re.findall(r'"(\w+) = (mooring_ros[\w.]+):main"',
                              (ROOT / "setup.py").read_text()))
    for exe, params in demo.launch_graph(_launch_values(log=tmp_path / "x.csv",
                                                        motion=motion)):
        assert scripts[exe] == demo.MODULES[exe]
        specs = importlib.import_module(demo.MODULES[exe]).PARAMS
        own = {k: v for k, v in params.items() if k != "use_sim_time"}
        assert set(own) <= set(specs), set(own) - set(specs)
        coerce_all(specs, own)


def test_setup_installs_the_launch_file():
    text = (ROOT / "setup.py").read_text()
    assert 'f"share/{package_name}/launch", sorted(glob("launch/*.launch.py"))' in text
    assert LAUNCH.name.endswith(".launch.py")
