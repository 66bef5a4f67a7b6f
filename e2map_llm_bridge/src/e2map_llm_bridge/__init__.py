"""E2Map language-model bridge: ROS-free library (no rospy imports here).

Modules (see e2map_llm_bridge/README.md):

* config        -- load config/llm_models.yaml: RoleSettings per role, GoalSettings, GroundingSettings
* errors        -- BridgeError and subclasses (code + message)
* backends      -- make_backend(settings): OpenAIBackend / OllamaBackend .chat(messages, images) -> ChatReply
* prompts       -- our prompts and few-shot examples of the three roles
* goal_program  -- parse_goal_program(text): strict ast validation of goal programs (never executed)
* rule_parser   -- parse_instruction(text): the offline goal parser ("offline:rule-parser")
* goal_selector -- GoalSelector(config).plan(instruction) -> Plan(calls, code, backend)
* encoders      -- MiniLMEncoder (all-MiniLM-L6-v2, int8 ONNX), HashingEncoder (tests), make_encoder()
* grounding     -- Grounder(e2map, encoder).ground(word) -> Cluster
* goal_resolver -- GoalResolver(e2map, encoder).resolve(plan, start_xy) -> [Goal(x, y, yaw, ...)]
* descriptor    -- EventDescriptor(config).describe(images, metadata) -> Description(text, model)
* evaluator     -- EmotionEvaluator(config).evaluate(description) -> Emotion(upsetness, guiltiness, score, ...)
* reflection    -- ReflectionPipeline, build_update_request(), JournalWriter, save_frames()
* events        -- event metadata dicts (ROS-free twin of e2map_msgs/Event)
* e2map_io      -- load_e2map / save_e2map (E2Map directory format v1, numpy, mmap)
* synth_map     -- synthetic E2Map of a labelled scene (stand-in for LSeg features)
* images        -- numpy / bytes / files -> JPEG/PNG data URLs
* cli           -- python3 -m e2map_llm_bridge.cli goals|describe|evaluate|ground|synth-map
"""

__version__ = "0.1.0"
