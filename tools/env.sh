# shellcheck shell=bash
# Source this file (path printed by `make -s env`) for a shell with the built workspace
# (.devel) and the Python virtualenv (.venv) on its paths.
_e2map_root="$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")/.." && pwd)"
if [ -f "$_e2map_root/.devel/setup.bash" ]; then
  # shellcheck disable=SC1091
  source "$_e2map_root/.devel/setup.bash"
else
  echo "e2map: $_e2map_root/.devel/setup.bash not found; run 'make build' first" >&2
fi
if [ -f "$_e2map_root/.venv/bin/activate" ]; then
  # shellcheck disable=SC1091
  VIRTUAL_ENV_DISABLE_PROMPT=1 source "$_e2map_root/.venv/bin/activate"
fi
export E2MAP_ROOT="$_e2map_root"
export ROS_HOME="${ROS_HOME:-$_e2map_root/.ros}"
export MUJOCO_GL="${MUJOCO_GL:-egl}"
unset _e2map_root
