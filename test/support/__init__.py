"""The tests' helpers: repository paths, the shipped configs, the command line in-process, and
the helper modules (ROS graph processes, bag files, the ECN runs, the MoorDyn and Python
reference codes)."""
from pathlib import Path

from mooring_ros.core import config

ROOT = Path(__file__).resolve().parents[2]
CONFIG_DIR = ROOT / "config"
SHIPPED = ("ecn_conf1", "ecn_conf2", "oc4_semisubmersible", "umaine_spar", "umaine_tlp")


def load(name: str) -> config.MooringConfig:
    return config.load(CONFIG_DIR / f"{name}.yaml")


def cli_main(*args) -> int:
    """``mooring_ros ARGS`` run in this process: the command line's entry point without a new
    interpreter's start-up and imports (about 0.8 CPU s a call), for tests that use a command
    only to make their reference; its exit code."""
    from mooring_ros import cli
    return cli.main([str(a) for a in args])


def default_signals() -> None:
    """A child's SIGINT and SIGTERM at their defaults (``subprocess.Popen(preexec_fn=...)``):
    a child inherits an ignored SIGINT, and Python then keeps it ignored (as a shell's
    background job), so a test that signals a child must not depend on what the test process
    was left with."""
    import signal
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)
