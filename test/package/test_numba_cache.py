"""The numba cache is keyed by the compiled modules' sources (mooring_ros._numba_cache): numba
itself checks a cached function against its own file only, so a changed callee in another file
would run its old machine code. References: the package's own sources (which modules compile),
a copy of them with one callee changed, a fresh interpreter importing the package."""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from mooring_ros import _numba_cache as nc

ROOT = Path(nc.__file__).resolve().parent
COMPILES = re.compile(r"^\s*@(numba\.)?(njit|jit|vectorize|guvectorize)\b", re.M)


def test_the_list_names_every_module_that_compiles_with_numba():
    found = {p.relative_to(ROOT).as_posix() for p in ROOT.rglob("*.py")
             if COMPILES.search(p.read_text())}
    assert found == set(nc.NUMBA_COMPILED)


def test_a_changed_callee_in_another_file_moves_the_cache(tmp_path):
    for rel in nc.NUMBA_COMPILED:
        (tmp_path / rel).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(ROOT / rel, tmp_path / rel)
    before = nc.cache_dir(tmp_path)
    assert before == nc.cache_dir(tmp_path) and before.parent == tmp_path / "__pycache__"
    implicit = tmp_path / "core/kernel/implicit.py"          # block.py's callee
    implicit.write_text(implicit.read_text().replace("ITERATIONS = 4", "ITERATIONS = 3"))
    assert nc.cache_dir(tmp_path) != before
    implicit.write_text((ROOT / "core/kernel/implicit.py").read_text())
    assert nc.cache_dir(tmp_path) == before


def test_importing_the_package_points_numba_there_and_drops_other_versions():
    stale = ROOT / "__pycache__" / "numba-000000000000"
    stale.mkdir(parents=True, exist_ok=True)
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    out = subprocess.run([sys.executable, "-c", "import numba, mooring_ros; "
                          "print(numba.config.CACHE_DIR)"], env=env, capture_output=True,
                         text=True, check=True, timeout=120).stdout.strip()
    assert Path(out) == nc.cache_dir() and not stale.exists()
    mine = "/tmp/somewhere/else"
    out = subprocess.run([sys.executable, "-c", "import mooring_ros, os; "
                          "print(os.environ['NUMBA_CACHE_DIR'])"],
                         env={**env, "NUMBA_CACHE_DIR": mine}, capture_output=True, text=True,
                         check=True, timeout=120).stdout.strip()
    assert out == mine
