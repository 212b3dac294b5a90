#!/usr/bin/env bash
# The main job (README `make demo`). It runs what the stack can do at this commit and reports it:
#   1. the robot model in rviz, headless, as a snapshot (build/demo/robot.png);
#   2. if the simulator and controller are built: the full stack walking over the strips course
#      (launch_configs/scripts/experiment.py), with snapshots and a report (build/demo/report.md).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/env.sh"
ws_enter_install
out=build/demo
mkdir -p "$out"
echo "[demo] rviz snapshot of the robot model"
bash src/launch_configs/scripts/snapshot.sh "$out/robot.png" 15 hexapod_description display.launch
share=$WS/install/share
if [[ -f $share/hexapod_sim/launch/sim.launch && -f $share/hexapod_control/launch/control.launch ]]; then
  /usr/bin/python3 src/launch_configs/scripts/experiment.py --demo --out "$out"
else
  {
    echo "# Demo report"
    echo
    echo "- robot model snapshot: robot.png"
    echo "- walking demo: not available at this commit (the simulator and controller are not integrated yet)"
  } >"$out/report.md"
fi
echo "[demo] report: $out/report.md"
cat "$out/report.md"
