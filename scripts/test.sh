#!/usr/bin/env bash
# Run the whole test suite in .venv (set up by scripts/setup.sh), ROS traffic on loopback only.
# With pytest-xdist installed the tests run in TEST_WORKERS processes (default 2, one per core
# of the 2-core reference machine), a test file per worker at a time (--dist loadfile: a file's
# module fixtures and cached runs are made once); each worker has its own ROS domain
# (test/conftest.py). TEST_WORKERS=0, or -n/-p no:xdist among the arguments, runs them in this
# one process.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/ros_env.sh
export PATH="$PWD/.venv/bin:$PATH"
PY=${TEST_PYTHON:-.venv/bin/python}
workers=${TEST_WORKERS:-2}
parallel=()
case " $* " in
  *" -n "*|*" -n"[0-9]*|*" --numprocesses"*|*"no:xdist"*) ;;
  *) if [ "$workers" -gt 0 ] && "$PY" -c "import xdist" 2>/dev/null; then
       parallel=(-n "$workers" --dist loadfile)
     fi ;;
esac
exec "$PY" -m pytest -q "${parallel[@]}" "$@"
