"""Command line of the bridge library (no ROS needed).

    python3 -m e2map_llm_bridge.cli goals --backend offline --jsonl < instructions.txt
    python3 -m e2map_llm_bridge.cli goals "go to the fridge, then between the table and the sofa" --map DIR
    python3 -m e2map_llm_bridge.cli describe --images A.jpg B.jpg C.jpg [--event-type collision --object chair ...]
    python3 -m e2map_llm_bridge.cli evaluate --description "I bumped into the chair."
    python3 -m e2map_llm_bridge.cli ground --map DIR fridge couch
    python3 -m e2map_llm_bridge.cli synth-map --scene config/maps/room --out DIR

Common options (before or after the command): --backend offline|openai|ollama,
--base-url URL, --model NAME, --config FILE. Output is JSON on stdout; errors go to
stderr as "error: <code>: <message>" with exit status 1 (2 for usage errors).
"""

import argparse
import json
import sys

from .config import BACKENDS, load_config
from .errors import BridgeError


def _common(p, suppress):
    d = argparse.SUPPRESS if suppress else None
    p.add_argument("--backend", choices=BACKENDS, default=d, help="model backend for the role used")
    p.add_argument("--base-url", default=d, help="server URL (OpenAI-compatible /v1, or Ollama)")
    p.add_argument("--model", default=d, help="model name")
    p.add_argument("--config", default=d, help="configuration YAML (default config/llm_models.yaml)")


def _event_flags(p):
    p.add_argument(
        "--event-type", default=None, help="collision, near_miss, human_appeared, door_opened, danger_sign, other"
    )
    p.add_argument("--object", default=None, help="object involved (label)")
    p.add_argument("--distance", type=float, default=None, help="robot-object distance [m]")
    p.add_argument("--robot-speed", type=float, default=None, help="robot speed [m/s]")
    p.add_argument("--object-speed", type=float, default=None, help="object speed [m/s]")
    p.add_argument(
        "--robot-pose",
        type=float,
        nargs=3,
        metavar=("X", "Y", "YAW"),
        default=None,
        help="robot pose at the event [m, m, rad]",
    )


def _metadata(a):
    if not any(
        v is not None for v in (a.event_type, a.object, a.distance, a.robot_speed, a.object_speed, a.robot_pose)
    ):
        return None
    m = {
        "event_type": a.event_type or "other",
        "object": a.object or "",
        "distance": a.distance,
        "robot_speed": a.robot_speed,
        "object_speed": a.object_speed,
    }
    if a.robot_pose:
        m["robot_pose"] = {"x": a.robot_pose[0], "y": a.robot_pose[1], "yaw": a.robot_pose[2]}
    return m


def build_parser():
    p = argparse.ArgumentParser(prog="python3 -m e2map_llm_bridge.cli", description=__doc__.split("\n\n")[0])
    _common(p, suppress=False)
    sub = p.add_subparsers(dest="command")
    g = sub.add_parser("goals", help="instruction(s) -> goal plan(s)")
    _common(g, True)
    g.add_argument("--jsonl", action="store_true", help="read instructions one per line on stdin, write JSON lines")
    g.add_argument("--map", default=None, help="E2Map directory: also resolve the goal poses")
    g.add_argument("--start", type=float, nargs=2, metavar=("X", "Y"), default=None, help="start position [m]")
    g.add_argument("--encoder", default=None, help="text encoder for --map (default from the config)")
    g.add_argument("instruction", nargs="*", help="instruction (default: read stdin)")
    d = sub.add_parser("describe", help="three frames (+ metadata) -> first-person description")
    _common(d, True)
    d.add_argument("--images", nargs=3, metavar=("BEFORE", "AT", "AFTER"), default=None)
    _event_flags(d)
    e = sub.add_parser("evaluate", help="description -> upsetness, guiltiness")
    _common(e, True)
    e.add_argument("--description", default=None, help="event description (default: read stdin)")
    _event_flags(e)
    gr = sub.add_parser("ground", help="object words -> cluster centroid and size on a map")
    _common(gr, True)
    gr.add_argument("--map", required=True, help="E2Map directory")
    gr.add_argument("--encoder", default=None, help="text encoder (default from the config)")
    gr.add_argument("--choose", choices=("confidence", "nearest", "largest"), default=None)
    gr.add_argument("--near", type=float, nargs=2, metavar=("X", "Y"), default=None)
    gr.add_argument("words", nargs="+")
    s = sub.add_parser("synth-map", help="write the synthetic E2Map of a labelled scene")
    _common(s, True)
    s.add_argument("--scene", required=True, help="scene directory (map yaml, objects.yaml, labels.pgm)")
    s.add_argument("--out", required=True, help="output E2Map directory")
    s.add_argument("--encoder", default=None)
    s.add_argument("--noise", type=float, default=0.1)
    s.add_argument("--seed", type=int, default=7)
    return p


def _config(a, role):
    cfg = load_config(getattr(a, "config", None))
    return cfg.with_overrides(
        backend=getattr(a, "backend", None),
        base_url=getattr(a, "base_url", None),
        model=getattr(a, "model", None),
        roles=[role] if role else None,
    )


def _encoder(cfg, name):
    from .encoders import make_encoder

    return make_encoder(name or cfg.grounding.encoder, tokenizer_path=cfg.grounding.tokenizer_path)


def _out(obj):
    sys.stdout.write(json.dumps(obj, sort_keys=False) + "\n")
    sys.stdout.flush()


def _instruction_text(line):
    """One --jsonl input line: plain text, or a JSON object with a "text" field (so a file of
    {"text", "plan"} records, such as the shared examples, can be fed back in)."""
    line = line.strip()
    if line.startswith("{"):
        try:
            rec = json.loads(line)
        except ValueError:
            return line
        if isinstance(rec, dict) and isinstance(rec.get("text"), str):
            return rec["text"].strip()
    return line


def cmd_goals(a):
    from .goal_selector import GoalSelector

    cfg = _config(a, "goal_selector")
    selector = GoalSelector(cfg)
    resolver = None
    if a.map:
        from .e2map_io import load_e2map
        from .goal_resolver import GoalResolver

        resolver = GoalResolver(load_e2map(a.map), _encoder(cfg, a.encoder), cfg.goals, cfg.grounding)
    if a.jsonl:
        lines = [_instruction_text(ln) for ln in sys.stdin]
    elif a.instruction:
        lines = [" ".join(a.instruction)]
    else:
        lines = [sys.stdin.read().strip()]
    if not a.jsonl and not any(ln.strip() for ln in lines):
        raise BridgeError("no instruction given (argument or stdin)", code="bad_instruction")
    failures = 0
    for text in lines:
        if not text:
            continue
        rec = {"text": text}
        try:
            plan = selector.plan(text)
            rec["plan"] = plan.as_lists()
            if not a.jsonl:
                rec["code"] = plan.code
                rec["backend"] = plan.backend
            if resolver is not None:
                rec["goals"] = [g.to_dict() for g in resolver.resolve(plan, tuple(a.start) if a.start else None)]
        except BridgeError as e:
            failures += 1
            rec.setdefault("plan", None)
            rec["error"] = str(e)
            sys.stderr.write("error: %s (instruction %r)\n" % (e, text))
        _out(rec)
    return 1 if failures else 0


def cmd_describe(a):
    from .descriptor import EventDescriptor

    cfg = _config(a, "event_descriptor")
    res = EventDescriptor(cfg).describe(a.images, _metadata(a))
    _out({"description": res.text, "model": res.model})
    return 0


def cmd_evaluate(a):
    from .evaluator import EmotionEvaluator

    cfg = _config(a, "emotion_evaluator")
    text = a.description if a.description is not None else sys.stdin.read()
    _out(EmotionEvaluator(cfg).evaluate(text, _metadata(a)).to_dict())
    return 0


def cmd_ground(a):
    from .e2map_io import load_e2map
    from .grounding import Grounder

    cfg = load_config(getattr(a, "config", None))
    if a.choose:
        cfg.grounding.choose = a.choose
    m = load_e2map(a.map)
    grounder = Grounder(
        m, _encoder(cfg, a.encoder or (m.encoder if m.encoder.startswith("test:") else None)), cfg.grounding
    )
    out, failures = {}, 0
    for w in a.words:
        try:
            out[w] = grounder.ground(w, near_xy=tuple(a.near) if a.near else None).to_dict(m.resolution)
        except BridgeError as e:
            failures += 1
            out[w] = {"error": str(e)}
            sys.stderr.write("error: %s\n" % e)
    _out(out)
    return 1 if failures else 0


def cmd_synth_map(a):
    from .synth_map import write_synthetic_map

    cfg = load_config(getattr(a, "config", None))
    m = write_synthetic_map(a.scene, a.out, _encoder(cfg, a.encoder), noise=a.noise, seed=a.seed)
    _out(
        {
            "map": a.out,
            "width": m.width,
            "height": m.height,
            "resolution": m.resolution,
            "observed_cells": int(m.feature_cells.size),
            "feature_dim": m.feature_dim,
            "encoder": m.encoder,
            "occupied_cells": int((m.occupancy == 100).sum()),
        }
    )
    return 0


COMMANDS = {
    "goals": cmd_goals,
    "describe": cmd_describe,
    "evaluate": cmd_evaluate,
    "ground": cmd_ground,
    "synth-map": cmd_synth_map,
}


def main(argv=None):
    parser = build_parser()
    a = parser.parse_args(argv)
    if not a.command:
        parser.print_usage(sys.stderr)
        sys.stderr.write("error: a command is required (%s)\n" % "|".join(COMMANDS))
        return 2
    try:
        return COMMANDS[a.command](a)
    except BridgeError as e:
        sys.stderr.write("error: %s\n" % e)
        return 1
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())
