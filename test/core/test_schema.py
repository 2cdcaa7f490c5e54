"""The one set of input checks (core/schema.py), the one error base class, and dt = 0's one
meaning (automatic) from every caller."""
import importlib
import inspect
import pkgutil
import textwrap

import pytest

import mooring_ros
from mooring_ros.core import config, moordyn_file, schema
from mooring_ros.core.model import MooringConfig
from mooring_ros.core.schema import ConfigError, MooringInputError


@pytest.mark.parametrize("call,message", [
    (lambda: schema.number(-2.0, "lines[0].length", positive=True),
     "lines[0].length: must be > 0, got -2.0"),
    (lambda: schema.number(-1, "seabed.damping", nonneg=True), "seabed.damping: must be >= 0, got -1"),
    (lambda: schema.number(0.5, "environment.waves.gamma", minimum=1),
     "environment.waves.gamma: must be >= 1, got 0.5"),
    (lambda: schema.number(float("inf"), "environment.g"), "environment.g: must be finite, got inf"),
    (lambda: schema.number("nan", "--dt"), "--dt: must be finite, got 'nan'"),
    (lambda: schema.number(True, "solver.dt"), "solver.dt: expected a number, got True"),
    (lambda: schema.number("3.4e5", "x", text=False), "x: expected a number, got '3.4e5'"),
    (lambda: schema.number("stiff", "EA"), "EA: expected a number, got 'stiff'"),
    (lambda: schema.integer(2.5, "lines[0].segments", minimum=1),
     "lines[0].segments: expected an integer >= 1, got 2.5"),
    (lambda: schema.integer(2.0, "seed"), "seed: expected an integer, got 2.0"),
    (lambda: schema.integer(False, "seed"), "seed: expected an integer, got False"),
    (lambda: schema.integer("40.5", "f.dat:19: NumSegs", text=True),
     "f.dat:19: NumSegs: expected an integer, got '40.5'"),
    (lambda: schema.vector([1, 2], "anchor"), "anchor: expected a list of 3 numbers, got [1, 2]"),
    (lambda: schema.vector([1, "x", 3], "anchor"), "anchor[1]: expected a number, got 'x'"),
    (lambda: schema.choice("rk5", "solver.integrator", config.INTEGRATORS),
     "solver.integrator: must be one of auto, central_difference, rkn, abm, rk4, generalized_alpha, got 'rk5'"),
    (lambda: schema.boolean("false", "solver.static_friction"),
     "solver.static_friction: expected true or false, got 'false'"),
    (lambda: schema.row("1 x", "f.txt:3"), "f.txt:3: expected numbers, got '1 x'"),
    (lambda: schema.take({"g": 1, "gg": 2}, "environment", {"g": 9.81}),
     "environment.gg: unknown key (allowed: g)"),
    (lambda: schema.take({}, "environment", {"depth": schema.REQUIRED}),
     "environment.depth: required field is missing"),
])
def test_validators_name_the_field_and_the_value(call, message):
    with pytest.raises(ConfigError) as e:
        call()
    assert str(e.value) == message


def test_validators_accept_what_they_should():
    assert schema.number("3.4e5", "x") == 3.4e5 and isinstance(schema.number(3, "x"), float)
    assert schema.number(0, "x", nonneg=True) == 0.0
    assert schema.integer(3, "x", minimum=3) == 3 and schema.integer(" 7", "x", text=True) == 7
    assert schema.vector((1, 2, 3), "x") == (1.0, 2.0, 3.0)
    assert schema.row("1 2.5 -3e2", "x", n=3) == [1.0, 2.5, -300.0]


def test_the_raised_error_is_the_callers_and_carries_field_value_reason():
    class Mine(MooringInputError, ValueError):
        pass
    with pytest.raises(Mine) as e:
        schema.number(-1.5, "parameter rate", positive=True, error=Mine)
    assert (e.value.field, e.value.value, e.value.reason) == ("parameter rate", -1.5,
                                                              "must be > 0, got -1.5")


def _error_classes():
    """Every exception class defined in the package (imported module by module)."""
    out = {}
    for m in pkgutil.walk_packages(mooring_ros.__path__, "mooring_ros."):
        if m.name.endswith(".__main__"):
            continue
        try:
            mod = importlib.import_module(m.name)
        except ImportError:          # rclpy-only modules without ROS, rerun without rerun
            continue
        for name, obj in vars(mod).items():
            if (inspect.isclass(obj) and issubclass(obj, BaseException)
                    and obj.__module__ == mod.__name__):
                out[f"{mod.__name__}.{name}"] = obj
    return out


def test_every_user_input_error_subclasses_the_one_base():
    classes = _error_classes()
    internal = {"mooring_ros.core.stepping._NonFinite",          # caught where raised
                "mooring_ros.core.stepping._GiveWay",            # (integrator auto's switch)
                # a signal during a run and the report of a run that stopped (its exit code
                # is the cause's): control flow, not input errors
                "mooring_ros.io.results.Terminated", "mooring_ros.io.results.RunStopped",
                "mooring_ros.batch.lifecycle.BatchStopped",
                "mooring_ros.ros.process.NodeFinished"}     # a node that ends its own run
    expected = {"ConfigError", "MoorDynFileError", "WaveFileError", "CatenaryError",
                "StabilityError", "SolverDiverged", "StaticsError", "MotionError",
                "ChannelError", "ExternalForceError", "PlatformError", "TableError",
                "WaveError", "StudyError", "ExportError", "RecordError", "UsageError",
                "TearingError"}
    assert expected <= {k.rsplit(".", 1)[1] for k in classes}
    for name, cls in classes.items():
        if name not in internal:
            assert issubclass(cls, MooringInputError), name
    # each keeps its builtin base, so older `except ValueError` / `except OSError` still catch
    from mooring_ros.core.system import SolverDiverged
    from mooring_ros.io.motion import MotionError
    assert issubclass(MotionError, ValueError) and issubclass(SolverDiverged, RuntimeError)


# ------------------------------------------------------------------ dt = 0: automatic, everywhere
def _fixed_dt_config() -> MooringConfig:
    cfg = config.load_config("lazy_wave_buoy")         # ships solver.dt 0.0005
    assert cfg.solver.dt == 0.0005
    return cfg


def test_override_none_keeps_the_configs_and_zero_is_automatic():
    cfg = _fixed_dt_config()
    assert cfg.overridden() is cfg
    assert cfg.overridden(dt=None).solver.dt == 0.0005
    assert cfg.overridden(dt=0.0).solver.dt == 0.0            # 0: the step control's step
    assert cfg.overridden(dt=0.001, mode="quasi-static").solver.mode == "quasi-static"
    with pytest.raises(ConfigError, match=r"solver\.dt: must be >= 0, got -1"):
        cfg.overridden(dt=-1)
    with pytest.raises(ConfigError, match=r"solver\.mode: must be one of"):
        cfg.overridden(mode="fast")


def test_dt_zero_in_yaml_and_on_the_command_line_is_automatic(tmp_path):
    from mooring_ros import cli
    from mooring_ros.core.system import MooringSystem
    auto = MooringSystem(config.load_config("ecn_conf1"))      # solver.dt: 0.0 in the file
    assert auto.dt == pytest.approx(0.8 * auto.dt_limit)
    args = cli.build_parser().parse_args(["simulate", "lazy_wave_buoy", "--dt", "0",
                                          "--output", "o.csv"])
    cfg = _fixed_dt_config().overridden(dt=args.dt)
    assert cfg.solver.dt == 0.0 and MooringSystem(cfg).dt != 0.0005


def test_dt_zero_in_a_batch_case_is_automatic(tmp_path):
    from mooring_ros.batch.cases import StudyError, load_study
    f = tmp_path / "cases.yaml"
    f.write_text(textwrap.dedent("""\
        cases:
          - {name: auto, config: lazy_wave_buoy, duration: 1, dt: 0}
          - {name: kept, config: lazy_wave_buoy, duration: 1}
        """))
    auto, kept = load_study(f).cases
    assert (auto.dt, kept.dt) == (0.0, None)
    f.write_text("cases:\n  - {name: a, config: lazy_wave_buoy, duration: 1, dt: -0.1}\n")
    with pytest.raises(StudyError, match=r"cases\.yaml line 2: cases\[0\]\.dt: must be >= 0, "
                                         r"got -0\.1"):
        load_study(f)


def test_dt_zero_for_the_node_is_automatic_and_unset_keeps_the_configs():
    pytest.importorskip("rclpy", reason="ROS 2 wheels: requirements/ros.txt")
    from mooring_ros.ros.params import ParameterError
    from mooring_ros.ros.pipeline import PARAMS, Pipeline
    base = {k: v for k, (v, _) in PARAMS.items()}
    assert base["dt"] is None

    def pipe(**p):
        return Pipeline({**base, "config": "lazy_wave_buoy", **p}, lambda m: None,
                        lambda *a: None)
    assert pipe().cfg.solver.dt == 0.0005
    assert pipe(dt=0.0).cfg.solver.dt == 0.0
    assert pipe(dt=0).cfg.solver.dt == 0.0
    with pytest.raises(ParameterError, match="parameter dt: must be >= 0, got -1.0"):
        pipe(dt=-1.0)
    with pytest.raises(ParameterError, match="parameter dt: expected a number, got '0'"):
        pipe(dt="0")


def test_dt_zero_for_the_platform_is_automatic():
    from mooring_ros.core import platform, platform_config
    model = platform_config.load(platform_config.platform_path("oc4_semisubmersible"))
    assert model.dt == 0.0
    assert platform.choose_dt(model, 5.0) == pytest.approx(0.1)      # min(0.1, limit / 10)
    assert platform.choose_dt(model, 0.5) == pytest.approx(0.05)


def test_one_source_of_each_default():
    """The loader's defaults are the dataclasses' (depth is required in both)."""
    from mooring_ros.core.model import Environment, Solver
    with pytest.raises(TypeError):
        Environment()                       # no default depth
    minimal = {"name": "m", "environment": {"depth": 50.0},
               "line_types": {"c": {"mass_per_length": 10.0, "EA": 1e8, "diameter": 0.1}},
               "lines": [{"type": "c", "length": 80.0, "anchor": [-50, 0, -50],
                          "fairlead": [0, 0, -5]}]}
    cfg = config.from_dict(minimal)
    assert cfg.solver == Solver() and cfg.lines[0].segments == 20
    assert (cfg.environment.g, cfg.environment.rho_w) == (Environment(1.0).g,
                                                          Environment(1.0).rho_w)
    with pytest.raises(ConfigError, match="environment.depth: required field is missing"):
        config.from_dict({**minimal, "environment": {}})


def test_moordyn_reader_and_the_config_model_import_no_cycle():
    import ast
    src = inspect.getsource(moordyn_file)
    names = {a.module for a in ast.walk(ast.parse(src)) if isinstance(a, ast.ImportFrom)}
    assert "config" not in names


def test_integer_fields_of_the_sea_go_through_the_one_integer_rule():
    minimal = {"name": "m", "environment": {"depth": 50.0, "waves": {
                   "type": "jonswap", "hs": 2.0, "tp": 8.0, "seed": 3, "components": 10}},
               "line_types": {"c": {"mass_per_length": 10.0, "EA": 1e8, "diameter": 0.1}},
               "lines": [{"type": "c", "length": 80.0, "anchor": [-50, 0, -50],
                          "fairlead": [0, 0, -5]}]}
    w = config.from_dict(minimal).environment.waves
    assert (w.seed, w.components) == (3, 10)
    minimal["environment"]["waves"]["components"] = 2.5
    with pytest.raises(ConfigError, match=r"environment\.waves\.components: expected an "
                                          r"integer >= 1, got 2\.5"):
        config.from_dict(minimal)
