#!/usr/bin/env bash
# Headless rviz snapshot: starts Xvfb (Mesa software GL), runs `roslaunch <pkg> <file> [args]` (which must
# start rviz), waits, and writes the screen to a PNG.
#   snapshot.sh OUT.png WAIT_SECONDS PKG LAUNCHFILE [roslaunch args...]
# A ROS master must be running (or the launch file starts one: roslaunch does if none is up).
set -euo pipefail
out=$1 wait_s=$2; shift 2
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
export LIBGL_ALWAYS_SOFTWARE=1
# Find a free display number.
disp=99
while [[ -e /tmp/.X11-unix/X$disp || -e /tmp/.X$disp-lock ]]; do disp=$((disp + 1)); done
Xvfb ":$disp" -screen 0 1200x900x24 -nolisten tcp >/dev/null 2>&1 &
xvfb=$!
cleanup() { [[ -n ${launch:-} ]] && kill -INT "$launch" 2>/dev/null && wait "$launch" 2>/dev/null; kill "$xvfb" 2>/dev/null || true; }
trap cleanup EXIT
for _ in $(seq 50); do [[ -e /tmp/.X11-unix/X$disp ]] && break; sleep 0.1; done
export DISPLAY=":$disp"
roslaunch "$@" >"${out%.png}.log" 2>&1 &
launch=$!
sleep "$wait_s"
if ! kill -0 "$launch" 2>/dev/null; then
  echo "snapshot: roslaunch $* exited early; see ${out%.png}.log" >&2
  exit 1
fi
import -display ":$disp" -window root "$out"
echo "snapshot: wrote $out"
