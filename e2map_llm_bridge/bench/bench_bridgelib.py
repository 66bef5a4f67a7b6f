#!/usr/bin/env python3
"""Benchmark of the ROS-free LLM bridge library (offline backends, MiniLM, grounding, goals).

Usage: python3 e2map_llm_bridge/bench/bench_bridgelib.py OUT.json
Writes one JSON object figure name -> number (times in ms, rates per second).
"""

import json
import os
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "src"))
REPO = os.path.normpath(os.path.join(HERE, "..", ".."))


def best_ms(fn, repeat=5, number=1):
    best = float("inf")
    for _ in range(repeat):
        t = time.perf_counter()
        for _ in range(number):
            fn()
        best = min(best, (time.perf_counter() - t) / number)
    return best * 1000.0


def main(out_path):
    from e2map_llm_bridge.config import load_config
    from e2map_llm_bridge.e2map_io import load_e2map
    from e2map_llm_bridge.encoders import MiniLMEncoder
    from e2map_llm_bridge.evaluator import parse_emotion_answer, rubric_evaluate
    from e2map_llm_bridge.goal_program import parse_goal_program
    from e2map_llm_bridge.goal_resolver import GoalResolver
    from e2map_llm_bridge.grounding import Grounder
    from e2map_llm_bridge.rule_parser import parse_instruction
    from e2map_llm_bridge.synth_map import write_synthetic_map

    cfg = load_config()
    examples = os.path.normpath(os.path.join(REPO, "..", "shared", "examples", "instructions_danger_sign.jsonl"))
    texts = (
        [json.loads(line)["text"] for line in open(examples)]
        if os.path.isfile(examples)
        else [
            "Go to the bottom side of the chair, then make your way to the picture, and finally stop at the microwave."
        ]
    )
    fig = {}
    fig["bridgelib_rule_parser_ms_per_instruction"] = best_ms(lambda: [parse_instruction(t) for t in texts]) / len(
        texts
    )
    prog = 'Sure:\n```python\ngo_to("picture")\ngo_bottom_of("chair")\ngo_between("table", "sofa")\n```'
    fig["bridgelib_goal_program_check_ms"] = best_ms(lambda: parse_goal_program(prog), number=100)
    ans = '{"upsetness": 2, "guiltiness": 3, "upsetness_reason": "a", "guiltiness_reason": "b"}'
    fig["bridgelib_emotion_json_check_ms"] = best_ms(lambda: parse_emotion_answer(ans), number=100)
    fig["bridgelib_rubric_ms"] = best_ms(lambda: rubric_evaluate("I collided with the chair."), number=100)

    t = time.perf_counter()
    enc = MiniLMEncoder()
    fig["bridgelib_minilm_load_ms"] = (time.perf_counter() - t) * 1000.0
    words = ["word%d" % i for i in range(16)]

    def encode_uncached():
        enc._cache.clear()  # measure the model, not the per-word cache
        enc.encode(words)

    fig["bridgelib_minilm_encode_16_words_ms"] = best_ms(encode_uncached)
    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        write_synthetic_map(os.path.join(REPO, "config", "maps", "room"), d, enc)
        fig["bridgelib_synth_room_map_ms"] = (time.perf_counter() - t) * 1000.0
        m = load_e2map(d)
        g = Grounder(m, enc, cfg.grounding)
        fig["bridgelib_ground_word_room_ms"] = best_ms(lambda: g.ground("fridge"))
        plan = parse_instruction(texts[-1])
        fig["bridgelib_resolve_plan_room_ms"] = best_ms(
            lambda: GoalResolver(m, grounder=g, goal_settings=cfg.goals).resolve(plan, (4.0, 1.0)), repeat=3
        )
        fig["bridgelib_resolve_plan_goals"] = len(plan)
    fig = {k: round(v, 4) for k, v in fig.items()}
    with open(out_path, "w") as f:
        json.dump(fig, f, indent=2, sort_keys=True)
    print(json.dumps(fig, indent=2, sort_keys=True))
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.stderr.write("usage: bench_bridgelib.py OUT.json\n")
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
