#!/usr/bin/env bash
# Runs a command with the package's environment: the venv, the catkin devel space, ROS on loopback.
# Usage: ./run.sh python -m pytest tests -q      ./run.sh roslaunch jaco_teach sim.launch
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
ws="$here/.build/ws"
if [ ! -f "$ws/devel/setup.bash" ] || [ ! -x "$here/.venv/bin/python" ]; then
  echo "run.sh: not built yet; run 'make setup' first" >&2
  exit 2
fi
# catkin's setup.sh reads the positional parameters (--extend, --local): keep the command's own
# arguments (a --help, say) away from it.
args=("$@")
set --
# shellcheck disable=SC1091
source "$ws/devel/setup.bash"
# shellcheck disable=SC1091
source "$here/.venv/bin/activate"
export ROS_IP=${ROS_IP:-127.0.0.1}
export ROS_MASTER_URI=${ROS_MASTER_URI:-http://127.0.0.1:11311}
export ROS_HOME=${ROS_HOME:-$here/.build/ros_home}
export JACO_TEACH_ROOT="$here"
exec "${args[@]}"
