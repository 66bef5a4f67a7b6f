# shellcheck shell=bash
# Shell helpers shared by the demo stages that start ROS (test/demo/NN_*.sh); source it,
# it runs nothing by itself (tools/demo.sh runs only the NN_*.sh stages).
#   demo_require_workspace STAGE PACKAGE  exit 1 unless roslaunch and PACKAGE are found
#   demo_pick_python                      sets python_bin (the venv's python3, else Debian's)
#   demo_private_master                   sets port to a free TCP port and points ROS_MASTER_URI
#                                         at a master on it (roslaunch -p "$port" starts it)
#   demo_launch LOG ARGS...               roslaunch -p "$port" ARGS in its own process group,
#                                         output to LOG; sets launch_pid
#   demo_stop_launch                      SIGINT to that process group, SIGKILL after 10 s,
#                                         so its nodes and master stop along with it

demo_require_workspace() {
  if ! command -v roslaunch >/dev/null || ! rospack find "$2" >/dev/null 2>&1; then
    echo "[$1] the workspace is not sourced (source \$(make -s env))" >&2
    exit 1
  fi
}

# rospy and matplotlib come from Debian's python3 (the venv sees them too); a pyenv python3 would not.
demo_pick_python() {
  if [ -n "${VIRTUAL_ENV:-}" ] && [ -x "$VIRTUAL_ENV/bin/python3" ]; then
    python_bin="$VIRTUAL_ENV/bin/python3"
  else
    python_bin=/usr/bin/python3
  fi
}

demo_private_master() {
  port="$("$python_bin" -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()')"
  export ROS_MASTER_URI="http://127.0.0.1:$port"
  export ROS_IP=127.0.0.1
  unset ROS_HOSTNAME
  export ROS_HOME="${ROS_HOME:-$root/.ros}"
}

launch_pid=""

# roslaunch in its own process group, so that stopping it takes its nodes and master along.
demo_launch() {
  local log="$1"
  shift
  setsid roslaunch -p "$port" "$@" >"$log" 2>&1 &
  launch_pid=$!
}

demo_stop_launch() {
  if [ -n "$launch_pid" ] && kill -0 "$launch_pid" 2>/dev/null; then
    kill -INT -- "-$launch_pid" 2>/dev/null
    for _ in $(seq 1 100); do
      kill -0 "$launch_pid" 2>/dev/null || break
      sleep 0.1
    done
    kill -KILL -- "-$launch_pid" 2>/dev/null
  fi
  if [ -n "$launch_pid" ]; then
    wait "$launch_pid" 2>/dev/null
  fi
}
