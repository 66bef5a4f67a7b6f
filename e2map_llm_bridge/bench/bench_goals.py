#!/usr/bin/env python3
"""Measured quality of the offline goal selector and of grounding (issue 10).

Usage: python3 e2map_llm_bridge/bench/bench_goals.py OUT.json [CASES.md]
Writes one JSON object figure name -> number:

* goals_offline_exact: share of exact plans on test/data/goal_instructions.jsonl (the
  offline parser with the sample room's labels, objects grounded with the calibrated
  threshold; an expected refusal that is refused counts as exact);
* goals_offline_silent_errors: plans that came out without an error but are wrong;
* goals_offline_refusals, goals_offline_cases: refused where a plan was expected; set size;
* grounding_synonym_auc: ROC AUC of the label score on test/data/grounding_pairs.json;
* grounding_threshold: the threshold calibrated there (Youden's J), with its TPR / FPR and
  grounding_separation (median positive minus median negative score);
* grounding_default_threshold: the shipped default (defaults.GROUNDING_MIN_SIMILARITY).

With CASES.md, also writes a table of every case that is not exact.
"""

import json
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))


def _cases_table(result):
    rows = ["| outcome | class | instruction | expected | got / error |", "|---|---|---|---|---|"]
    for c in result["cases"]:
        if c["outcome"] != "exact":
            got = json.dumps(c["got"]) if c["got"] is not None else c["error"][:160]
            rows.append("| %s | %s | %s | %s | %s |" % (c["outcome"], c["class"], c["text"], json.dumps(c["expected"]),
                                                       got.replace("|", "/")))  # fmt: skip
    return "\n".join(rows) + "\n"


def main(out_path, cases_path=None):
    from e2map_llm_bridge.defaults import GROUNDING_MIN_SIMILARITY
    from e2map_llm_bridge.encoders import make_encoder
    from e2map_llm_bridge.goal_eval import evaluate
    from e2map_llm_bridge.grounding_calibration import calibrate

    encoder = make_encoder("minilm")
    cal = calibrate(encoder)
    res = evaluate(encoder)
    fig = {
        "goals_offline_exact": round(res["exact_share"], 4),
        "goals_offline_silent_errors": res["silent_errors"],
        "goals_offline_refusals": res["refusals"],
        "goals_offline_cases": res["total"],
        "grounding_synonym_auc": round(cal["auc"], 4),
        "grounding_threshold": round(cal["threshold"], 4),
        "grounding_threshold_tpr": round(cal["tpr"], 4),
        "grounding_threshold_fpr": round(cal["fpr"], 4),
        "grounding_separation": round(cal["separation"], 4),
        "grounding_default_threshold": GROUNDING_MIN_SIMILARITY,
    }
    with open(out_path, "w") as f:
        json.dump(fig, f, indent=2, sort_keys=True)
    if cases_path:
        with open(cases_path, "w") as f:
            f.write("# Offline goal selector: cases that are not exact\n\n" + _cases_table(res))
    print(json.dumps(fig, indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    if len(sys.argv) not in (2, 3):
        sys.stderr.write("usage: bench_goals.py OUT.json [CASES.md]\n")
        sys.exit(2)
    sys.exit(main(*sys.argv[1:]))
