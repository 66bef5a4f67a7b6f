# Model settings of model_faults.test: the reflection roles on a local OpenAI-compatible
# server that misbehaves on purpose (rostest_model_faults.py, port 18931); short timeouts.
roles:
  goal_selector: {backend: offline}
  event_descriptor: {backend: openai, model: faulty, base_url: "http://127.0.0.1:18931/v1", api_key_required: "false",
                     timeout: 1.0, retries: 1, backoff: 0.1, answer_retries: 0}
  emotion_evaluator: {backend: openai, model: faulty, base_url: "http://127.0.0.1:18931/v1", api_key_required: "false",
                      timeout: 1.0, retries: 1, backoff: 0.1, answer_retries: 0}
