#!/usr/bin/env bash
# make lint: style and size checks of every source git tracks or would add (not ignored), in
# parallel; prints each check's findings and a closing line naming the checks that failed
# (exit 1 if any).
#   C++      clang-format --dry-run -Werror (.clang-format)
#   Python   ruff check and ruff format --check, suffix-less ROS nodes included (ruff.toml)
#   shell    shellcheck -x on *.sh and suffix-less sh/bash scripts (.shellcheckrc)
#   sizes    tools/check_lengths.py: files <= 500 lines, functions <= 80 (tools/length_allowlist.txt)
# make format (tools/lint.sh --fix): clang-format -i, ruff check --fix, ruff format, in place.
set -uo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
cd "$root" || exit 1

# The venv's tools (tools/requirements.txt) first, then the Debian ones (tools/apt-packages.txt).
export PATH="$root/.venv/bin:/usr/bin:$PATH"
python=python3
[ -x "$root/.venv/bin/python3" ] && python="$root/.venv/bin/python3"

missing=()
for tool in clang-format shellcheck ruff; do
  command -v "$tool" >/dev/null || missing+=("$tool")
done
"$python" -c "import lizard" 2>/dev/null || missing+=("lizard (Python)")
if [ ${#missing[@]} -gt 0 ]; then
  echo "[lint] missing: ${missing[*]} (make deps installs them)" >&2
  exit 1
fi

mapfile -t cxx < <(git ls-files --cached --others --exclude-standard '*.cpp' '*.hpp' '*.h' '*.cc')
# Shell scripts: *.sh plus suffix-less files with a sh/bash shebang (.ci/run).
mapfile -t shell < <(git ls-files --cached --others --exclude-standard | while read -r f; do
  case "${f##*/}" in
    *.sh) echo "$f" ;;
    *.*) ;;
    *) [ -f "$f" ] && head -n1 "$f" | grep -qE '^#!.*\b(ba)?sh\b' && echo "$f" ;;
  esac
done)

if [ "${1:-}" = "--fix" ]; then
  echo "[format] clang-format -i (${#cxx[@]} C++ files)"
  clang-format -i "${cxx[@]}"
  echo "[format] ruff check --fix"
  ruff check --fix --exit-zero .
  echo "[format] ruff format"
  ruff format .
  echo "[format] done; findings above need a hand fix (make lint lists what is left)"
  exit 0
fi

logs="$(mktemp -d -t e2map_lint.XXXXXX)"
trap 'rm -rf "$logs"' EXIT

# Each check writes its findings to $logs/<name>.log and its exit status to $logs/<name>.rc.
check_clang_format() {
  clang-format --dry-run -Werror "${cxx[@]}" 2>"$logs/clang-format.raw"
  local rc=$?
  if [ $rc -ne 0 ]; then
    local files=()
    mapfile -t files < <(grep -oE '^[^:]+:[0-9]+:[0-9]+: error' "$logs/clang-format.raw" | cut -d: -f1 | sort -u)
    echo "${#files[@]} of ${#cxx[@]} C++ files need formatting (make format applies it):"
    printf '  %s\n' "${files[@]}"
  fi
  return $rc
}
check_ruff() { ruff check --output-format concise . 2>&1; }
check_ruff_format() { ruff format --check --output-format concise . 2>&1; }
check_shellcheck() { shellcheck -x -f gcc "${shell[@]}" 2>&1; }
check_lengths() { "$python" tools/check_lengths.py; }

checks=(clang-format ruff ruff-format shellcheck lengths)
for name in "${checks[@]}"; do
  fn="check_${name//-/_}"
  ( "$fn" >"$logs/$name.log" 2>&1; echo $? >"$logs/$name.rc" ) &
done
wait

failed=()
for name in "${checks[@]}"; do
  rc="$(cat "$logs/$name.rc" 2>/dev/null || echo 1)"
  if [ "$rc" -eq 0 ]; then
    echo "[lint] $name: ok"
  else
    echo "[lint] $name: FAILED"
    sed 's/^/  /' "$logs/$name.log"
    failed+=("$name")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "[lint] failed: ${failed[*]}"
  exit 1
fi
echo "[lint] all checks passed (${#cxx[@]} C++ files, ${#shell[@]} shell scripts, Python by ruff.toml)"
