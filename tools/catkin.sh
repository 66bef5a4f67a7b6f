#!/usr/bin/env bash
# Runs catkin_make with Debian's python first on PATH; arguments are passed through.
set -eo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
export PATH="/usr/bin:$PATH"
unset PYTHONPATH
# shellcheck disable=SC1091
source /opt/ros/noetic/setup.bash 2>/dev/null || true
cd "$root"
catkin_make "$@"
