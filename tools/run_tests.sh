#!/usr/bin/env bash
# Runs every test of the stack and prints the closing line "N passed, N failed".
#  1. catkin run_tests: gtests and rostests registered in the packages' CMake files
#  2. pytest on the ROS-free Python library tests (e2map_llm_bridge/test, no ROS master needed)
# Exit status is non-zero if any test failed or a suite did not produce results.
set -uo pipefail
# shellcheck source=enter_env.sh
source "$(dirname "$0")/enter_env.sh"
results="$root/.build/test_results"
rm -rf "$results"
mkdir -p "$results"
status=0

echo "[test] catkin run_tests (gtest + rostest)"
bash tools/catkin.sh --source "$root" --build "$root/.build" -DCATKIN_DEVEL_PREFIX="$root/.devel" \
  -DPYTHON_EXECUTABLE=/usr/bin/python3 run_tests -j1 || status=1

for pkgdir in e2map_llm_bridge/test test/python; do
  [ -d "$pkgdir" ] || continue
  if ls "$pkgdir"/test_*.py >/dev/null 2>&1; then
    name="$(echo "$pkgdir" | tr '/' '_')"
    echo "[test] pytest $pkgdir"
    mkdir -p "$results/pytest"
    python3 -m pytest -q -p no:cacheprovider "$pkgdir" --junitxml="$results/pytest/pytest-$name.xml" || status=1
  fi
done

python3 "$root/tools/test_summary.py" "$results" || status=1
exit $status
