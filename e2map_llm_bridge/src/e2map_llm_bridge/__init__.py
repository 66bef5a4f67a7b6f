"""E2Map language-model bridge: the ROS-free library (no ROS module is imported anywhere in
this package; test_ros_free.py checks). Its ROS adapters are the package e2map_llm_bridge_ros.

Modules (see e2map_llm_bridge/README.md):

* config        -- load config/llm_models.yaml: RoleSettings per role, GoalSettings, GroundingSettings
* errors        -- BridgeError and subclasses (code + message)
* backends      -- make_backend(settings): OpenAIBackend / OllamaBackend .chat(messages, images) -> ChatReply
* prompts       -- our prompts and few-shot examples of the three roles
* goal_program  -- parse_goal_program(text), check_calls(calls): strict validation of goal programs (never executed)
* rule_parser   -- parse_instruction(text, matcher=None): the offline goal parser ("offline:rule-parser")
* phrases       -- the parser's words: input checks, noun phrases, map-vocabulary matching, typo correction
* goal_selector -- GoalSelector(config).plan(instruction, matcher=None) -> Plan(calls, code, backend, corrections)
* goal_eval     -- the offline selector measured on the labelled instruction set (bench, tests)
* encoders      -- MiniLMEncoder (all-MiniLM-L6-v2, int8 ONNX), HashingEncoder (tests), make_encoder()
* grounding     -- Grounder(e2map, encoder).ground(word) -> Cluster (label, similarity); LabelVocabulary
* grounding_calibration -- ROC AUC and Youden threshold of label scores on the shipped pair set
* goal_resolver -- GoalResolver(e2map, encoder).resolve(plan, start_xy) -> [Goal(x, y, yaw, ...)]
* descriptor    -- EventDescriptor(config).describe(images, metadata) -> Description(text, model)
* evaluator     -- EmotionEvaluator(config).evaluate(description) -> Emotion(upsetness, guiltiness, score, ...)
* reflection    -- ReflectionPipeline.run()/.reflect(), frames_for_event(), build_update_request(),
                   JournalWriter, save_frames()
* event_gate    -- EventGate: one reflection per repeated event (reflection node)
* frame_buffer  -- FrameBuffer: stamped camera frames, triplet(t, h, timeout) (reflection node)
* episode       -- EpisodeRunner: goals in order, stop / reflect / resume or end (instruction node)
* settings      -- one dataclass per node: every parameter's default, unit and meaning
* defaults      -- numbers shared with the C++ stack (EmotionConfig mirror, robot radius, goal tolerance)
* paths         -- resolve_path() of path parameters
* venv          -- add_active_virtualenv() for nodes run by /usr/bin/python3
* events        -- event metadata dicts (ROS-free twin of e2map_msgs/Event)
* e2map_io      -- load_e2map / save_e2map (E2Map directory format v1, numpy, mmap)
* synth_map     -- synthetic E2Map of a labelled scene (stand-in for LSeg features)
* map_source    -- what --map accepts: E2Map directory, e2map.yaml, map_server YAML + objects.yaml
* images        -- numpy / bytes / files -> JPEG/PNG data URLs
* cli           -- python3 -m e2map_llm_bridge.cli goals|describe|evaluate|ground|synth-map
"""

__version__ = "0.1.0"
