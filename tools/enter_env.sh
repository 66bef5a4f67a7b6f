# Sourced by the make scripts (run_tests.sh, bench.sh, demo.sh): sets $root to the
# repository root, changes to it and loads tools/env.sh (workspace + venv).
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
# ROS's setup scripts read unset variables: source them without -u.
set +u
# shellcheck disable=SC1091
source tools/env.sh
set -u
