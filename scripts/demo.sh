#!/usr/bin/env bash
# The main job: platform_motion + mooring_node on a loopback-only ROS graph, the OC4
# semisubmersible moorings in a moderate sea-like motion (surge 5 m at 100 s + 0.5 m at 8 s,
# heave 3 m at 17.5 s, started over 20 s) for 200 s of sim time, with a live summary line.
# The run is logged to out/demo_run.csv and plotted to out/demo_run.png.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/ros_env.sh
mkdir -p out
.venv/bin/mooring_demo --duration "${DEMO_DURATION:-200}" --log out/demo_run.csv
.venv/bin/python scripts/plot_run.py out/demo_run.csv out/demo_run.png
