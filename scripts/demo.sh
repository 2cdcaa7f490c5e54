#!/usr/bin/env bash
# The main job: the OC4 semisubmersible moorings in a moderate sea-like platform motion
# (surge 5 m at 100 s + 0.5 m at 8 s, heave 3 m at 17.5 s, started over 20 s) for 200 s,
# written to out/.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/ros_env.sh
mkdir -p out
.venv/bin/mooring_ros simulate oc4_semisubmersible --duration "${DEMO_DURATION:-200}" \
  --harmonic surge 5 100 --harmonic surge 0.5 8 --harmonic heave 3 17.5 \
  --ramp 20 --output-dt 0.1 --output out/demo_oc4.csv
.venv/bin/python scripts/plot_run.py out/demo_oc4.csv out/demo_oc4.png
