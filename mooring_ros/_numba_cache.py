"""Where numba caches the compiled kernels: a directory keyed by the compiled modules' sources.

numba checks a cached function against its own source file only: a kernel whose callee in
another file changed (``kernel.block`` calling ``kernel.implicit``) loads the old machine code
for the callee, silently, until its own file changes too. After a ``git pull`` that would run
old arithmetic beside new. So the cache lives in ``__pycache__/numba-<hash>`` under the
package, the hash of every module that compiles with numba (the ``NUMBA_COMPILED`` list below,
kept by test/package/test_numba_cache.py), and the other versions' directories there are
removed. A ``NUMBA_CACHE_DIR`` the user set is kept as it is. Where the package directory is not
writable the cache goes to ``~/.cache/mooring_ros``.
"""
from __future__ import annotations

import hashlib
import os
import shutil
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent

#: the modules with numba-compiled functions (relative to the package)
NUMBA_COMPILED = (
    "core/catenary.py", "core/line.py", "core/plausibility.py", "core/waves.py",
    "core/kernel/banded.py", "core/kernel/bed.py", "core/kernel/bending.py",
    "core/kernel/block.py", "core/kernel/data.py", "core/kernel/forces.py",
    "core/kernel/implicit.py", "core/kernel/implicit_tick.py", "core/kernel/knots.py",
    "core/kernel/rigid.py", "core/kernel/schemes.py", "core/kernel/span.py",
    "core/kernel/tables.py", "core/kernel/tick.py", "core/kernel/visco.py",
)


def sources_hash(root: Path = ROOT) -> str:
    """The hash of the compiled modules' sources under ``root`` (12 hex digits)."""
    h = hashlib.sha256()
    for rel in NUMBA_COMPILED:
        h.update(rel.encode())
        h.update((root / rel).read_bytes())
    return h.hexdigest()[:12]


def cache_dir(root: Path = ROOT) -> Path:
    """The cache directory of the sources under ``root``."""
    base = root / "__pycache__"
    if not os.access(base if base.exists() else root, os.W_OK):
        base = Path.home() / ".cache" / "mooring_ros"
    return base / f"numba-{sources_hash(root)}"


def configure() -> None:
    """Point numba's cache at :func:`cache_dir` (unless NUMBA_CACHE_DIR is set), the other
    versions' directories removed."""
    if os.environ.get("NUMBA_CACHE_DIR"):
        return
    try:
        path = cache_dir()
    except OSError:
        return                                  # (sources not readable: numba's default)
    os.environ["NUMBA_CACHE_DIR"] = str(path)
    if "numba" in sys.modules:                  # (imported before us: its config already read)
        from numba.core import config
        config.CACHE_DIR = str(path)
    for old in path.parent.glob("numba-*"):
        if old != path:
            shutil.rmtree(old, ignore_errors=True)
