#!/usr/bin/env bash
# make sanitize: the gtests of the ROS-free packages (e2map_core, e2map_planner) built with
# AddressSanitizer (leaks included) and UndefinedBehaviorSanitizer into .build-sanitize /
# .devel-sanitize (the normal build is not touched), then run; any sanitizer report or test
# failure fails the target. Not part of make test: the separate build takes minutes.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root" || exit 1
# Eigen turns its malloc fast path off under ASan (handmade aligned blocks); the system's PCL
# was built with it on, so Eigen buffers PCL allocates would be freed the wrong way (a false
# heap-buffer-overflow). glibc's malloc is 16-byte aligned: keep the fast path, as PCL does.
san="-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined -DEIGEN_MALLOC_ALREADY_ALIGNED=1"
start=$(date +%s)
if ! bash tools/catkin.sh --source "$root" --build "$root/.build-sanitize" \
    -DCATKIN_DEVEL_PREFIX="$root/.devel-sanitize" -DPYTHON_EXECUTABLE=/usr/bin/python3 \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS="$san" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DCMAKE_SHARED_LINKER_FLAGS="-fsanitize=address,undefined" \
    -DCATKIN_WHITELIST_PACKAGES="e2map_core;e2map_planner" -j"${JOBS:-2}" tests; then
  echo "[sanitize] build failed"
  exit 1
fi
built=$(date +%s)
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:halt_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
passed=0 failed=0
for t in "$root"/.devel-sanitize/lib/e2map_core/{test,costmap_test}_* "$root"/.devel-sanitize/lib/e2map_planner/test_*; do
  [ -x "$t" ] || continue
  if "$t" > "$root/.build-sanitize/$(basename "$t").log" 2>&1; then
    passed=$((passed + 1))
  else
    failed=$((failed + 1))
    echo "[sanitize] FAILED $(basename "$t") (log: .build-sanitize/$(basename "$t").log)"
    grep -m 5 -E "ERROR: (Address|Leak)Sanitizer|runtime error|FAILED" "$root/.build-sanitize/$(basename "$t").log"
  fi
done
end=$(date +%s)
echo "[sanitize] $passed gtest programs clean, $failed failed (build $((built - start)) s, run $((end - built)) s)"
[ "$failed" -eq 0 ]
