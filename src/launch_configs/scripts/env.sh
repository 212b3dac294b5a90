# Sourced by the workspace scripts: Debian's python3 and ROS first on PATH (pyenv shadows them), and the
# workspace root in $WS.
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
WS=$(cd "$(dirname "${BASH_SOURCE[0]}")/../../.." && pwd)
export WS
export ROS_PYTHON_VERSION=3
export PYTHONNOUSERSITE=1
# Third-party C++ wheels (cmeel prefix) installed by setup/install_deps.sh
if [[ -d $WS/build/third_party/cmeel.prefix ]]; then
  export CMAKE_PREFIX_PATH=$WS/build/third_party/cmeel.prefix${CMAKE_PREFIX_PATH:+:$CMAKE_PREFIX_PATH}
  export LD_LIBRARY_PATH=$WS/build/third_party/cmeel.prefix/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
fi
ws_source_install() {
  # setup.bash of a merged colcon install; catkin's setup scripts reference unset variables.
  set +u
  # shellcheck disable=SC1091
  source "$WS/install/setup.bash"
  set -u
}
ws_enter_install() {
  # cd to the workspace root with its install space sourced (the scripts that run what was built).
  cd "$WS"
  ws_source_install
}
