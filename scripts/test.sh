#!/usr/bin/env bash
# Run the whole test suite in .venv (set up by scripts/setup.sh), ROS traffic on loopback only.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/ros_env.sh
export PATH="$PWD/.venv/bin:$PATH"
exec .venv/bin/python -m pytest -q "$@"
