# Deliberate overrides of the LLM bridge nodes' parameters, loaded by launch/llm_bridge.launch;
# each top-level key is one node's private namespace.
# Every parameter with its unit, meaning and default is a field of the node's settings
# dataclass in e2map_llm_bridge/src/e2map_llm_bridge/settings.py (GoalSelectorSettings,
# ReflectionSettings, InstructionSettings; tables in e2map_llm_bridge/README.md). Write a key
# here only to change its default for this stack, never to repeat it (test_settings.py checks).
# The model backends (per role: backend, model, temperature, timeouts, retries) are in
# config/llm_models.yaml (parameter models_config).

goal_selector: {}
reflection: {}
instruction: {}
