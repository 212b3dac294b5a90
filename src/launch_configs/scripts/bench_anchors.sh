#!/usr/bin/env bash
# make bench-anchors: hexapod_perception and ANYbotics elevation_mapping side by side on the same clouds.
#
# 1. Builds elevation_mapping and its dependencies (grid_map core/ros/msgs/cv/sdf, kindr, kindr_ros,
#    message_logger, filters) into build/anchors/ (a catkin workspace of its own, -j1, Release), from the
#    source archives in ../shared/anchors/ when that folder exists, otherwise by cloning the same commits.
#    Third-party code: never copied into src/.
# 2. Runs hexapod_perception_anchors (hexapod_perception/test/anchors_player.cpp): it renders the same
#    walk over the strips for both pipelines (160 x 120 = 19k and 320 x 240 = 76k points, 30 Hz, TF
#    50 ms ahead), plays it to our ElevationMappingNodelet and to elevation_mapping one pipeline at a
#    time through a roscore of its own, and prints
#    BENCH perception.side_by_side.{19k,76k} ours_median_ms=... em_median_ms=... ratio_median=... ...
# Options: --no-build (reuse build/anchors), --build-only; any other argument goes to the player
# (e.g. --clouds N; ANCHORS_CLOUDS=N sets the clouds per run, default 600 = 20 s).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../../.." && pwd)
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
anchors="$root/build/anchors"
ws="$anchors/ws"
shared="$root/../shared/anchors"

build=1 run=1
player_args=()
for a in "$@"; do
  case $a in
    --no-build) build=0 ;;
    --build-only) run=0 ;;
    *) player_args+=("$a") ;;
  esac
done

# Commits (= ../shared/anchors/README.md).
repos=(
  "elevation_mapping https://github.com/ANYbotics/elevation_mapping f4b082c64a3e660980da53b33c7936a8f2a2ea22"
  "grid_map https://github.com/ANYbotics/grid_map 73a5b61fc80c09be8a5744997b3ee3e6902a98fb"
  "kindr https://github.com/ANYbotics/kindr 32800890d546e306f73c3ee3091fb6903452f925"
  "kindr_ros https://github.com/ANYbotics/kindr_ros 9b7d573d4fdeabe902b4496ce1058d69a7aa73d1"
  "message_logger https://github.com/ANYbotics/message_logger 856c064447d1cee861f2fcc8399446bf50d37f0e"
  "filters https://github.com/ros/filters 310202edc6ba62b1cb448ad23ba9e7681d329ae1"
)

if ((build)); then
  # Debian packages elevation_mapping needs beyond the project's.
  missing=()
  for p in libtf-conversions-dev libcv-bridge-dev libopencv-dev; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
  done
  if ((${#missing[@]})); then
    echo "[anchors] installing ${missing[*]}" >&2
    SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
    $SUDO apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
  fi

  stamp="$anchors/.sources"
  if [[ ! -f $stamp ]]; then
    rm -rf "$ws/src"
    mkdir -p "$ws/src"
    for r in "${repos[@]}"; do
      read -r name url commit <<<"$r"
      archive=$(ls "$shared/$name-${commit:0:7}.tar.gz" 2>/dev/null || true)
      if [[ -n $archive ]]; then
        echo "[anchors] $name from $archive" >&2
        tar xzf "$archive" -C "$ws/src"
      else
        echo "[anchors] $name: cloning $url at $commit" >&2
        git clone -q "$url" "$ws/src/$name"
        git -C "$ws/src/$name" checkout -q "$commit"
      fi
    done
    # Only the grid_map packages elevation_mapping needs (the archive holds these; a clone has more).
    for d in "$ws"/src/grid_map/*/; do
      case $(basename "$d") in
        grid_map_core|grid_map_ros|grid_map_msgs|grid_map_cv|grid_map_sdf) ;;
        *) [[ -f $d/package.xml ]] && touch "$d/CATKIN_IGNORE" ;;
      esac
    done
    # The two changes needed on Debian 12 (README): demos and rviz plugins out, pluginlib v5 header.
    for d in elevation_mapping/elevation_mapping_demos kindr_ros/kindr_rviz_plugins \
             kindr_ros/multi_dof_joint_trajectory_rviz_plugins; do
      [[ -d $ws/src/$d ]] && touch "$ws/src/$d/CATKIN_IGNORE"
    done
    grep -rl 'pluginlib/class_list_macros.h>' "$ws/src/grid_map" 2>/dev/null |
      xargs -r sed -i 's#pluginlib/class_list_macros.h>#pluginlib/class_list_macros.hpp>#'
    touch "$stamp"
  fi

  if [[ ! -x $ws/devel/lib/elevation_mapping/elevation_mapping ]]; then
    echo "[anchors] catkin_make (Release, -j1) in $ws: takes several minutes" >&2
    (cd "$ws" && env -u ROS_DISTRO ROS_VERSION=1 ROS_PYTHON_VERSION=3 \
      catkin_make -DCMAKE_BUILD_TYPE=Release -DCATKIN_ENABLE_TESTING=OFF -j1 >"$anchors/build.log" 2>&1) ||
      { echo "[anchors] build FAILED: $anchors/build.log" >&2; tail -30 "$anchors/build.log" >&2; exit 1; }
  fi
fi

em="$ws/devel/lib/elevation_mapping/elevation_mapping"
((run)) || exit 0
[[ -x $em ]] || { echo "[anchors] $em missing (run without --no-build)" >&2; exit 1; }
source "$here/env.sh"
ws_enter_install
player="$WS/install/lib/hexapod_perception/hexapod_perception_anchors"
[[ -x $player ]] || { echo "[anchors] $player missing: make build first" >&2; exit 1; }
ours_cfg="$WS/install/share/hexapod_perception/config/perception.yaml"
em_cfg="$WS/install/share/hexapod_perception/bench/elevation_mapping_hexapod.yaml"
out="$WS/build/bench"
mkdir -p "$out"
: >"$out/anchors_runs.txt"
# elevation_mapping's libraries (grid_map, kindr, ...) come from its own devel space.
export LD_LIBRARY_PATH="$ws/devel/lib:${LD_LIBRARY_PATH:-}"

# A master of our own on a free port (other ROS graphs may run on this machine).
port=$(/usr/bin/python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_IP=127.0.0.1
export ROS_LOG_DIR="$out/anchors_ros_log"
roscore -p "$port" >"$out/anchors_roscore.log" 2>&1 &
core=$!
pipe=""
cleanup() {
  [[ -n $pipe ]] && kill "$pipe" 2>/dev/null && wait "$pipe" 2>/dev/null
  kill "$core" 2>/dev/null; wait "$core" 2>/dev/null
  true
}
trap cleanup EXIT
for _ in $(seq 100); do rosparam list >/dev/null 2>&1 && break; sleep 0.2; done
rosparam set /use_sim_time false

clouds=${ANCHORS_CLOUDS:-600}
for size in 19k:160:120 76k:320:240; do
  IFS=: read -r label w h <<<"$size"
  for pipeline in ours em; do
    rosparam delete /elevation_map >/dev/null 2>&1 || true
    rosparam delete /elevation_mapping >/dev/null 2>&1 || true
    if [[ $pipeline == ours ]]; then
      rosparam load "$ours_cfg" /elevation_map
      /usr/lib/nodelet/nodelet standalone hexapod_perception/ElevationMappingNodelet __name:=elevation_map \
        >"$out/anchors_${pipeline}_$label.log" 2>&1 &
    else
      rosparam load "$em_cfg" /elevation_mapping
      # Its devel space on top (pluginlib finds filters, grid_map through ROS_PACKAGE_PATH).
      (set +u; source "$ws/devel/setup.bash" --extend; exec "$em" __name:=elevation_mapping) \
        >"$out/anchors_${pipeline}_$label.log" 2>&1 &
    fi
    pipe=$!
    echo "[anchors] $pipeline at $label ($w x $h, $clouds clouds)" >&2
    line=$("$player" --pipeline "$pipeline" --width "$w" --height "$h" --clouds "$clouds" --pid "$pipe" \
      "${player_args[@]}" 2>>"$out/anchors_player.log" | grep '^RUN ' || true)
    kill "$pipe" 2>/dev/null; wait "$pipe" 2>/dev/null || true
    pipe=""
    [[ -n $line ]] || { echo "[anchors] no result for $pipeline at $label (see $out/anchors_*.log)" >&2; exit 1; }
    echo "$line size=$label" | tee -a "$out/anchors_runs.txt" >&2
  done
done

/usr/bin/python3 - "$out/anchors_runs.txt" <<'PY' | tee "$out/anchors.txt"
import sys
runs = {}
for line in open(sys.argv[1]):
    kv = dict(p.split("=", 1) for p in line.split()[1:])
    runs[(kv["pipeline"], kv["size"])] = kv
for size in ("19k", "76k"):
    o, e = runs[("ours", size)], runs[("em", size)]
    f = lambda d, k: float(d[k])
    print(f"BENCH perception.side_by_side.{size} ours_median_ms={f(o,'median_ms'):.2f} ours_p95_ms={f(o,'p95_ms'):.2f} "
          f"em_median_ms={f(e,'median_ms'):.2f} em_p95_ms={f(e,'p95_ms'):.2f} "
          f"ratio_median={f(o,'median_ms')/f(e,'median_ms'):.2f} ratio_p95={f(o,'p95_ms')/f(e,'p95_ms'):.2f} "
          f"ours_rmse_mm={f(o,'rmse_mm'):.2f} em_rmse_mm={f(e,'rmse_mm'):.2f} "
          f"ours_dropped={int(o['dropped'])} em_dropped={int(e['dropped'])} clouds={int(o['clouds'])} "
          f"points={float(o['points_mean']):.0f} ours_cpu_pct={f(o,'cpu_pct'):.0f} em_cpu_pct={f(e,'cpu_pct'):.0f}")
PY
