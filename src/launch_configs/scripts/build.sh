#!/usr/bin/env bash
# Builds the workspace in Release with colcon (default) or catkin_make (--catkin-make).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
cd "$WS"
jobs=${HEXAPOD_BUILD_JOBS:-$(nproc)}
cmake_args=(-DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 -DCATKIN_ENABLE_TESTING=ON)
if [[ ${1:-} == --catkin-make ]]; then
  catkin_make -C "$WS" --build build_catkin -j"$jobs" "${cmake_args[@]}"
  exit 0
fi
export MAKEFLAGS="-j$jobs"
colcon build --base-paths src --merge-install --build-base build/colcon --install-base install \
  --event-handlers console_direct- console_cohesion+ summary+ \
  --cmake-args "${cmake_args[@]}" ${HEXAPOD_COLCON_ARGS:-}
