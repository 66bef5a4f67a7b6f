# Model roles of the E2Map language-model bridge (e2map_llm_bridge/README.md).
# backend: offline (deterministic, no network) | openai (OpenAI or any OpenAI-compatible
# base_url: Ollama http://localhost:11434/v1, vLLM, llama.cpp server) | ollama (native API).
# API keys come from the environment variable named by api_key_env, never from this file.
roles:
  goal_selector:            # instruction -> goal program (paper: Llama 3)
    backend: offline
    model: llama3
    temperature: 0.0
    max_tokens: 256
    timeout: 30.0           # s per request
    retries: 2              # extra attempts on timeouts, HTTP 429 and 5xx
    backoff: 1.0            # s before the first retry, doubled each time
    base_url: ""            # "" = OpenAI
    api_key_env: OPENAI_API_KEY
    api_key_required: auto  # auto: a key is required only without base_url
    answer_retries: 2       # extra attempts after a refused program
  event_descriptor:         # three frames -> first-person description (paper: GPT-4o, T = 0.1)
    backend: offline
    model: gpt-4o
    temperature: 0.1
    max_tokens: 600
    timeout: 60.0
    retries: 2
    backoff: 1.0
    base_url: ""
    api_key_env: OPENAI_API_KEY
    api_key_required: auto
    answer_retries: 1
    image_format: jpeg      # jpeg | png data URLs
    image_max_side: 640     # px; longer image side is scaled down to this (0 = keep)
  emotion_evaluator:        # description -> upsetness, guiltiness (paper: Llama 3 via Ollama)
    backend: offline
    model: llama3
    temperature: 0.0
    max_tokens: 300
    timeout: 30.0
    retries: 2
    backoff: 1.0
    base_url: ""
    api_key_env: OPENAI_API_KEY
    api_key_required: auto
    answer_retries: 2       # extra attempts after malformed / out-of-range JSON
    json_mode: false        # true: ask for a JSON answer (response_format json_object / Ollama format json)
goals:
  max_goals: 8              # programs with more goal calls are refused
  max_answer_chars: 4000    # longer answers are refused unparsed
  margin: 0.8               # m beyond the object's extreme point (left/right/top/bottom)
  clearance: 0.25           # m from the goal cell to the nearest obstacle/unknown cell
  search_radius: 1.5        # m around the ideal point searched for a free cell
  unknown_is_free: false
grounding:
  encoder: minilm           # all-MiniLM-L6-v2 (int8 ONNX, offline) | hashing (tests only)
  tokenizer_path: ""        # vocab.txt / tokenizer.json; "" = from an installed package
  neutral_words: [other, floor, wall]
  min_cluster_cells: 4
  min_mean_similarity: 0.0
  # min_similarity: 0.4325  # cosine; on a labelled map a word whose best label scores lower is
  #                         # refused, naming the nearest labels (grounding and the offline parser).
  #                         # Default: defaults.GROUNDING_MIN_SIMILARITY, calibrated (Youden's J) on
  #                         # test/data/grounding_pairs.json; uncomment only to relax or tighten it
  choose: confidence        # confidence (authors) | nearest (VLMaps) | largest
  use_obstacles_only: false
