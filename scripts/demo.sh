#!/usr/bin/env bash
# The main job, the closed loop: floating_platform + mooring_node on a loopback-only ROS graph,
# the OC4 semisubmersible floating on its moorings in an irregular sea (JONSWAP Hs 3 m, Tp 10 s,
# Morison waves on the platform, the same sea on the lines) with a thrust step (a gust of
# 800 kN at hub height at half the run), on sim time, for 200 s, with a live summary line.
# The run is recorded to the bag out/demo_bag, logged to out/demo_run.csv (tensions, wrench)
# and out/demo_platform.csv (platform coordinates) and plotted to out/demo_run.png.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/ros_env.sh
mkdir -p out
rm -rf out/demo_bag
.venv/bin/mooring_demo --duration "${DEMO_DURATION:-200}" --log out/demo_run.csv \
    --platform-log out/demo_platform.csv --record out/demo_bag
.venv/bin/mooring_ros plot out/demo_run.csv --platform out/demo_platform.csv --output out/demo_run.png
