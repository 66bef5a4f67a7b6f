#!/usr/bin/env bash
# Demo stage: the offline goal selector on the sample instructions (a copy of
# shared/examples/instructions_danger_sign.jsonl kept with the bridge tests; E2MAP_EXAMPLES
# names another {"text", "plan"} JSONL file).
# Writes results/goal_plans.jsonl (the CLI's output) and results/goal_plans.md (a table
# comparing each plan with the expected one).
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
cd "$root"
examples="${E2MAP_EXAMPLES:-$root/e2map_llm_bridge/test/data/instructions_danger_sign.jsonl}"
mkdir -p results
if [ ! -f "$examples" ]; then
  echo "[goal_plans] no examples file at $examples" >&2
  exit 1
fi
# The CLI reads {"text": ...} records as instructions, so the examples go in as they are.
python3 -m e2map_llm_bridge.cli goals --backend offline --jsonl < "$examples" > results/goal_plans.jsonl
python3 - "$examples" results/goal_plans.jsonl results/goal_plans.md <<'PY'
import json, sys
expected = [json.loads(l) for l in open(sys.argv[1]) if l.strip()]
got = [json.loads(l) for l in open(sys.argv[2]) if l.strip()]
rows, ok = [], 0
for exp, out in zip(expected, got):
    same = exp["plan"] == out["plan"]
    ok += same
    fmt = lambda plan: "; ".join("%s(%s)" % (c[0], ", ".join(c[1:])) for c in plan)
    rows.append("| %s | %s | %s |" % (exp["text"], fmt(out["plan"]), "yes" if same else "**no**, expected " + fmt(exp["plan"])))
with open(sys.argv[3], "w") as fh:
    fh.write("# Goal plans of the offline goal selector (offline:rule-parser)\n\n")
    fh.write("%d of %d plans equal the expected ones.\n\n" % (ok, len(expected)))
    fh.write("| instruction | plan | as expected |\n|---|---|---|\n")
    fh.write("\n".join(rows) + "\n")
print("[goal_plans] %d/%d plans as expected -> %s" % (ok, len(expected), sys.argv[3]))
PY
