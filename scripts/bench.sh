#!/usr/bin/env bash
# The benchmark against MoorDyn (bench/run.py), with the loopback-only ROS settings.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/ros_env.sh
exec .venv/bin/python bench/run.py "$@"
