#!/usr/bin/env bash
# A docs step, not run by CI or the tests: remakes docs/img/rerun_view.png, a screenshot of the
# native Rerun viewer (.venv/bin/rerun, from rerun-sdk) opening `mooring_ros view`'s recording
# of a short demo run (mooring_demo: the OC4 semi floating in a JONSWAP sea, Hs 3 m, Tp 10 s,
# the gust at half the run, recorded by mooring_node as scripts/demo.sh records it), on the
# layout of mooring_ros/viz/blueprint.py.
#
#   bash scripts/screenshot_view.sh [BAG]
#     BAG  view this bag instead of recording the demo (e.g. bags/oc4_demo_run: a calm sea)
#   SHOT_DURATION=20 (simulated seconds of the demo), SHOT_OUT=docs/img/rerun_view.png
#
# Needs a display and software rendering, from Debian's packages: xvfb (the X server),
# mesa-vulkan-drivers (lavapipe: the viewer runs on Vulkan; its GL backend on llvmpipe lacks
# the R32Float render target it needs) and imagemagick (the resize to 1600 x 1000, 256
# colours). Everything stays on loopback: the ROS graph (scripts/ros_env.sh), the viewer's
# port (127.0.0.1, a free one), an X server without TCP; Rerun's analytics are turned off.
set -euo pipefail
cd "$(dirname "$0")/.."
out=${SHOT_OUT:-docs/img/rerun_view.png}
bag=${1:-}
case "$bag" in -h|--help) sed -n '2,16p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;; esac
for t in Xvfb convert; do
  command -v "$t" > /dev/null || {
    echo "screenshot_view.sh: error: '$t' not found (apt-get install xvfb mesa-vulkan-drivers" \
         "imagemagick)" >&2; exit 2; }
done
py=.venv/bin/python
rerun=.venv/bin/rerun
[ -x "$rerun" ] || { echo "screenshot_view.sh: error: no $rerun (rerun-sdk)" >&2; exit 2; }
export PYTHONPATH="$PWD${PYTHONPATH:+:$PYTHONPATH}"      # this checkout's package
work=$(mktemp -d)
xpid=
cleanup() { [ -z "$xpid" ] || kill "$xpid" 2> /dev/null || true; rm -rf "$work"; }
trap cleanup EXIT
if [ -z "$bag" ]; then
  source scripts/ros_env.sh
  bag=$work/demo_bag
  "$py" -m mooring_ros.ros.demo --duration "${SHOT_DURATION:-20}" --real-time-factor 0 \
      --log "$work/demo_run.csv" --platform-log "$work/demo_platform.csv" --record "$bag"
fi
.venv/bin/mooring_ros view "$bag" --save "$work/view.rrd" --quiet
"$rerun" analytics disable > /dev/null 2>&1
display=90                                   # the first free X display from :90
while [ -e "/tmp/.X11-unix/X$display" ] || [ -e "/tmp/.X$display-lock" ]; do
  display=$((display + 1))
done
Xvfb ":$display" -screen 0 1600x1000x24 -nolisten tcp > "$work/xvfb.log" 2>&1 &
xpid=$!
for _ in $(seq 50); do [ -e "/tmp/.X11-unix/X$display" ] && break; sleep 0.1; done
port=$("$py" -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0));
print(s.getsockname()[1])')
# --screenshot-to: the viewer loads the file, draws the layout, saves the window and exits
DISPLAY=":$display" timeout 300 "$rerun" --bind 127.0.0.1 --port "$port" --renderer vulkan \
    --hide-welcome-screen --window-size 1600x1000 --screenshot-to "$work/full.png" \
    "$work/view.rrd" > "$work/rerun.log" 2>&1 || {
  echo "screenshot_view.sh: error: the viewer did not take the screenshot:" >&2
  grep -E "ERROR|Error" "$work/rerun.log" | tail -3 >&2; exit 1; }
mkdir -p "$(dirname "$out")"
convert "$work/full.png" -resize 1600x1000 -colors 256 "PNG8:$out"
echo "screenshot_view.sh: $out ($(($(stat -c %s "$out") / 1024)) kB)"
