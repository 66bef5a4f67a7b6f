"""Configuration of the bridge: per-role model settings, goal and grounding parameters.

The YAML file (default ``config/llm_models.yaml`` of the repository) has the sections
``roles`` (``goal_selector``, ``event_descriptor``, ``emotion_evaluator``), ``goals``
and ``grounding``; every key is optional and defaults to the dataclass field below.
Unknown keys are refused (typos must not be silently ignored).

API keys are never stored here: ``api_key_env`` names the environment variable
that holds the key (see :func:`RoleSettings.resolve_api_key`).
"""

import copy
import os
from dataclasses import asdict, dataclass, field, fields
from typing import Dict, List

import yaml

from .defaults import GROUNDING_MIN_SIMILARITY
from .errors import ConfigError

#: The three model roles of E2Map (Kim et al. 2024, Sec. III-B/C).
ROLES = ("goal_selector", "event_descriptor", "emotion_evaluator")
#: Backends a role can use.
BACKENDS = ("offline", "openai", "ollama")


@dataclass
class RoleSettings:
    """Model settings of one role."""

    backend: str = "offline"  #: offline | openai | ollama
    model: str = ""  #: model name sent to the server (e.g. gpt-4o, llama3)
    temperature: float = 0.0  #: sampling temperature
    max_tokens: int = 512  #: answer length limit [tokens]
    timeout: float = 30.0  #: per-request timeout [s]
    retries: int = 2  #: extra attempts after a failed request (timeouts, 5xx, 429)
    backoff: float = 1.0  #: first retry delay [s], doubled after each retry
    base_url: str = (
        ""  #: server URL ("" = OpenAI; Ollama: http://localhost:11434/v1 for openai, http://localhost:11434 for ollama)
    )
    api_key_env: str = "OPENAI_API_KEY"  #: environment variable holding the API key
    api_key_required: str = "auto"  #: auto | true | false (auto: required only without base_url)
    answer_retries: int = 2  #: extra attempts after a malformed answer (evaluator JSON, goal program)
    top_k: int = 0  #: ollama backend only: top_k sampling option (0 = server default)
    json_mode: bool = False  #: emotion evaluator: ask the server for a JSON answer (response_format / format)
    image_format: str = "jpeg"  #: jpeg | png: encoding of images sent as data URLs
    image_max_side: int = 640  #: images are downscaled so that the longer side is at most this [px] (0 = keep)

    def validate(self, role="role"):
        """Check types and ranges; raises ConfigError naming the bad key."""
        if self.backend not in BACKENDS:
            raise ConfigError("%s.backend must be one of %s, got %r" % (role, "/".join(BACKENDS), self.backend))
        if str(self.api_key_required).lower() not in ("auto", "true", "false"):
            raise ConfigError("%s.api_key_required must be auto, true or false, got %r" % (role, self.api_key_required))
        if self.image_format not in ("jpeg", "png"):
            raise ConfigError("%s.image_format must be jpeg or png, got %r" % (role, self.image_format))
        for name, lo in (
            ("temperature", 0.0),
            ("max_tokens", 1),
            ("timeout", 0.001),
            ("retries", 0),
            ("backoff", 0.0),
            ("answer_retries", 0),
            ("top_k", 0),
            ("image_max_side", 0),
        ):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, float)) or value != value or value < lo:
                raise ConfigError("%s.%s must be a number >= %s, got %r" % (role, name, lo, value))
        if self.backend != "offline" and not self.model:
            raise ConfigError("%s.model must be set for backend %s" % (role, self.backend))

    def key_required(self):
        """True if this role needs an API key (see ``api_key_required``)."""
        mode = str(self.api_key_required).lower()
        if mode == "true":
            return True
        if mode == "false":
            return False
        return self.backend == "openai" and not self.base_url

    def resolve_api_key(self, environ=None):
        """The API key from the environment variable ``api_key_env``.

        Returns the key, or a placeholder ("none") when no key is needed (local
        OpenAI-compatible servers ignore it). Raises ConfigError when a required
        key is missing, so a node fails at start, not at the first event.
        """
        env = os.environ if environ is None else environ
        key = env.get(self.api_key_env, "") if self.api_key_env else ""
        if key:
            return key
        if self.key_required():
            raise ConfigError(
                "no API key: set the environment variable %s (or api_key_env / base_url / "
                "api_key_required: false for a server that needs no key)" % (self.api_key_env or "<api_key_env>"),
                code="missing_api_key",
            )
        return "none"

    def label(self):
        """Backend/model label used in outputs, e.g. ``openai:gpt-4o``."""
        return "%s:%s" % (self.backend, self.model)


@dataclass
class GoalSettings:
    """Goal selector and goal-point parameters."""

    max_goals: int = 8  #: goal programs with more calls are refused
    max_answer_chars: int = 4000  #: longer model answers are refused unparsed
    margin: float = 0.8  #: distance beyond the object's extreme point [m] (authors: ~0.8 m)
    clearance: float = 0.25  #: a goal cell needs no obstacle within this radius [m]
    search_radius: float = 1.5  #: how far from the ideal point a free cell is searched [m]
    unknown_is_free: bool = False  #: may goals lie on unknown cells?

    def validate(self):
        if int(self.max_goals) < 1:
            raise ConfigError("goals.max_goals must be >= 1")
        if int(self.max_answer_chars) < 16:
            raise ConfigError("goals.max_answer_chars must be >= 16")
        for name in ("margin", "clearance", "search_radius"):
            v = getattr(self, name)
            if not isinstance(v, (int, float)) or v != v or v < 0:
                raise ConfigError("goals.%s must be a number >= 0, got %r" % (name, v))


@dataclass
class GroundingSettings:
    """Object grounding on the map's per-cell features (Kim et al. 2024, Sec. III-B)."""

    encoder: str = "minilm"  #: minilm | hashing (tests) | the name of a registered encoder
    tokenizer_path: str = ""  #: vocab.txt or tokenizer.json for minilm ("" = search installed packages)
    neutral_words: List[str] = field(default_factory=lambda: ["other"])  #: competing "background" words
    min_cluster_cells: int = 4  #: clusters with fewer cells are rejected
    min_mean_similarity: float = 0.0  #: clusters whose mean cosine similarity is lower are rejected
    #: on a labelled map, a word whose best label scores lower is refused (calibrated, see defaults.py)
    min_similarity: float = GROUNDING_MIN_SIMILARITY
    choose: str = "confidence"  #: confidence (authors: highest mean similarity x size) | nearest (VLMaps) | largest
    use_obstacles_only: bool = False  #: consider only occupied cells (off: every observed cell)

    def validate(self):
        if self.choose not in ("confidence", "nearest", "largest"):
            raise ConfigError("grounding.choose must be confidence, nearest or largest, got %r" % self.choose)
        if int(self.min_cluster_cells) < 1:
            raise ConfigError("grounding.min_cluster_cells must be >= 1")
        if not isinstance(self.neutral_words, list) or not self.neutral_words:
            raise ConfigError("grounding.neutral_words must be a non-empty list")
        if not -1.0 <= float(self.min_similarity) <= 1.0:
            raise ConfigError("grounding.min_similarity must lie in [-1, 1], got %r" % self.min_similarity)


#: Per-role defaults that differ from RoleSettings' (the paper: Llama 3 selects goals
#: and evaluates, GPT-4o describes at temperature 0.1).
ROLE_DEFAULTS = {
    "goal_selector": {"model": "llama3", "temperature": 0.0, "max_tokens": 256},
    "event_descriptor": {"model": "gpt-4o", "temperature": 0.1, "max_tokens": 600, "timeout": 60.0},
    "emotion_evaluator": {"model": "llama3", "temperature": 0.0, "max_tokens": 300},
}


@dataclass
class BridgeConfig:
    """Everything the library is configured with."""

    roles: Dict[str, RoleSettings] = field(default_factory=dict)
    goals: GoalSettings = field(default_factory=GoalSettings)
    grounding: GroundingSettings = field(default_factory=GroundingSettings)
    source: str = ""  #: file it was loaded from ("" = defaults)

    def role(self, name):
        """Settings of one role (KeyError-free: ConfigError for unknown roles)."""
        if name not in ROLES:
            raise ConfigError("unknown role %r (roles: %s)" % (name, ", ".join(ROLES)))
        return self.roles[name]

    def with_overrides(self, backend=None, base_url=None, model=None, roles=None):
        """A copy with backend / base_url / model replaced for the given roles (default all).

        This is what the CLI's ``--backend``, ``--base-url`` and ``--model`` do.
        """
        out = copy.deepcopy(self)
        for name in roles or ROLES:
            r = out.roles[name]
            if backend is not None:
                r.backend = backend
            if base_url is not None:
                r.base_url = base_url
            if model is not None:
                r.model = model
            r.validate(name)
        return out

    def to_dict(self):
        return {
            "roles": {k: asdict(v) for k, v in self.roles.items()},
            "goals": asdict(self.goals),
            "grounding": asdict(self.grounding),
        }


def _fill(cls, data, where):
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError("%s must be a mapping, got %r" % (where, type(data).__name__))
    names = {f.name: f for f in fields(cls)}
    kwargs = {}
    for key, value in data.items():
        if key not in names:
            raise ConfigError("unknown key %s.%s (known: %s)" % (where, key, ", ".join(sorted(names))))
        default = getattr(cls(), key)
        if isinstance(default, bool):
            if not isinstance(value, bool):
                raise ConfigError("%s.%s must be true or false, got %r" % (where, key, value))
        elif isinstance(default, float) and isinstance(value, int) and not isinstance(value, bool):
            value = float(value)
        elif isinstance(default, str) and value is None:
            value = ""
        elif isinstance(default, str) and isinstance(value, bool):
            value = "true" if value else "false"
        elif default is not None and not isinstance(value, type(default)):
            raise ConfigError("%s.%s must be of type %s, got %r" % (where, key, type(default).__name__, value))
        kwargs[key] = value
    return cls(**kwargs)


def default_config_path():
    """``config/llm_models.yaml`` of the repository (or $E2MAP_LLM_CONFIG if set)."""
    env = os.environ.get("E2MAP_LLM_CONFIG")
    if env:
        return env
    here = os.path.dirname(os.path.abspath(__file__))
    candidates = [os.path.join(here, "..", "..", "..", "config", "llm_models.yaml")]
    root = os.environ.get("E2MAP_ROOT")
    if root:
        candidates.insert(0, os.path.join(root, "config", "llm_models.yaml"))
    for c in candidates:
        if os.path.isfile(c):
            return os.path.normpath(c)
    return ""


def config_from_dict(data, source=""):
    """Build and validate a BridgeConfig from a parsed YAML mapping."""
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError("the configuration must be a mapping")
    for key in data:
        if key not in ("roles", "goals", "grounding"):
            raise ConfigError("unknown top-level key %r (known: roles, goals, grounding)" % key)
    roles_data = data.get("roles") or {}
    if not isinstance(roles_data, dict):
        raise ConfigError("roles must be a mapping")
    for name in roles_data:
        if name not in ROLES:
            raise ConfigError("unknown role %r (roles: %s)" % (name, ", ".join(ROLES)))
    roles = {}
    for name in ROLES:
        merged = dict(ROLE_DEFAULTS[name])
        given = roles_data.get(name) or {}
        if not isinstance(given, dict):
            raise ConfigError("roles.%s must be a mapping" % name)
        merged.update(given)
        r = _fill(RoleSettings, merged, "roles." + name)
        r.validate("roles." + name)
        roles[name] = r
    goals = _fill(GoalSettings, data.get("goals"), "goals")
    goals.validate()
    grounding = _fill(GroundingSettings, data.get("grounding"), "grounding")
    grounding.validate()
    return BridgeConfig(roles=roles, goals=goals, grounding=grounding, source=source)


def load_config(path=None):
    """Load a configuration file; ``path=None`` uses :func:`default_config_path`
    (and the built-in defaults if there is none). Raises ConfigError on bad files."""
    if path is None:
        path = default_config_path()
        if not path:
            return config_from_dict({}, source="")
    try:
        with open(path, "r") as f:
            data = yaml.safe_load(f)
    except (IOError, OSError) as e:
        raise ConfigError("cannot read configuration %s: %s" % (path, e))
    except yaml.YAMLError as e:
        raise ConfigError("configuration %s is not valid YAML: %s" % (path, e))
    return config_from_dict(data, source=path)
