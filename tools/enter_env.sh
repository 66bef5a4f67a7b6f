# shellcheck shell=bash
# Sourced by the make scripts (run_tests.sh, bench.sh, demo.sh): sets $root to the
# repository root, changes to it and loads tools/env.sh (workspace + venv).
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root" || exit 1
# ROS's setup scripts read unset variables: source them without -u.
set +u
# shellcheck source=env.sh
source tools/env.sh
set -u
