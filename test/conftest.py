"""Shared fixtures: repository paths and shipped configs."""
from pathlib import Path

import pytest

from mooring_ros.core import config

ROOT = Path(__file__).resolve().parent.parent
CONFIG_DIR = ROOT / "config"
SHIPPED = ("ecn_conf1", "ecn_conf2", "oc4_semisubmersible", "umaine_spar", "umaine_tlp")


def load(name: str) -> config.MooringConfig:
    return config.load(CONFIG_DIR / f"{name}.yaml")


@pytest.fixture(scope="session")
def root() -> Path:
    return ROOT
