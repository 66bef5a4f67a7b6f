"""Chat backends for the model roles.

* :class:`OpenAIBackend` (``openai``): the official ``openai`` client against OpenAI or
  any OpenAI-compatible server (``base_url``: Ollama's ``/v1``, vLLM, llama.cpp server).
* :class:`OllamaBackend` (``ollama``): Ollama's native ``/api/chat`` (stdlib HTTP): images
  as base64 per message, and options the OpenAI route does not carry (``top_k``).
* ``offline``: no chat backend; the role classes (GoalSelector, EventDescriptor,
  EmotionEvaluator) run their deterministic offline implementation instead.

Both chat backends have the same interface: ``chat(messages, images=None, json_mode=False)
-> ChatReply``. ``messages`` is a list of ``{"role": "system"|"user"|"assistant",
"content": str}``; ``images`` (numpy RGB arrays, JPEG/PNG bytes or file paths) are
attached to the last user message. Transient failures (timeouts, connection errors,
HTTP 429 and 5xx) are retried ``retries`` times with exponential backoff (``backoff``,
doubled after each retry), then reported as :class:`BackendError` / :class:`BackendTimeout`;
other HTTP errors are reported at once. A server's ``Retry-After`` (seconds or an HTTP date,
on 429 or 503) lengthens the wait to what it asks, at most :data:`MAX_RETRY_AFTER` seconds.
"""

import email.utils
import json
import time
import urllib.error
import urllib.request
from dataclasses import dataclass

from .config import RoleSettings, load_config
from .errors import BackendError, BackendTimeout, ConfigError
from .images import image_base64, image_data_url

#: longest wait [s] a server's Retry-After may ask for before a retry
MAX_RETRY_AFTER = 60.0


def retry_after_seconds(value, now=None):
    """Seconds a ``Retry-After`` header value asks to wait (delta-seconds or an HTTP date),
    None if absent or unreadable, never negative."""
    if value is None:
        return None
    value = str(value).strip()
    try:
        return max(0.0, float(value))
    except ValueError:
        pass
    try:
        when = email.utils.parsedate_to_datetime(value)
    except (TypeError, ValueError, IndexError):
        return None
    if when is None:
        return None
    return max(0.0, when.timestamp() - (time.time() if now is None else now))


@dataclass
class ChatReply:
    """A model's answer."""

    text: str  #: the answer text
    model: str  #: backend label, e.g. "openai:gpt-4o"
    attempts: int = 1  #: requests made (1 + retries used)


def _attach_images_openai(messages, urls):
    out = [dict(m) for m in messages]
    if not urls:
        return out
    for i in range(len(out) - 1, -1, -1):
        if out[i]["role"] == "user":
            parts = [{"type": "text", "text": out[i]["content"]}]
            parts += [{"type": "image_url", "image_url": {"url": u}} for u in urls]
            out[i]["content"] = parts
            return out
    raise BackendError("images given but no user message to attach them to")


class ChatBackend(object):
    """Common retry loop. Subclasses implement ``_request(messages, images, json_mode) -> str``
    and classify exceptions with ``_transient(exc)``."""

    kind = "abstract"

    def __init__(self, settings, sleep=time.sleep):
        if not isinstance(settings, RoleSettings):
            raise ConfigError("backend settings must be a RoleSettings")
        settings.validate(self.kind)
        self.settings = settings
        self._sleep = sleep

    @property
    def label(self):
        """``<backend>:<model>``, as written into every output."""
        return "%s:%s" % (self.kind, self.settings.model)

    def chat(self, messages, images=None, json_mode=False):
        """Send a chat request; returns ChatReply or raises BackendError/BackendTimeout."""
        attempts = int(self.settings.retries) + 1
        delay = float(self.settings.backoff)
        last = None
        for attempt in range(1, attempts + 1):
            try:
                text = self._request(messages, images, json_mode)
                return ChatReply(text=text if text is not None else "", model=self.label, attempts=attempt)
            except BackendError:
                raise
            except Exception as e:  # noqa: BLE001 - classified below; anything unexpected is reported, not raised raw
                transient, timeout, what = self._classify(e)
                last = (timeout, what)
                if not transient or attempt == attempts:
                    break
                asked = retry_after_seconds(self._retry_after(e))
                wait = delay if asked is None else max(delay, min(asked, MAX_RETRY_AFTER))
                if wait > 0:
                    self._sleep(wait)
                delay *= 2.0
        timeout, what = last
        msg = "%s failed after %d attempt(s): %s" % (self.label, attempt, what)
        if timeout:
            raise BackendTimeout(msg)
        raise BackendError(msg)

    def _request(self, messages, images, json_mode):
        raise NotImplementedError

    def _classify(self, exc):
        """(transient, is_timeout, description) of an exception."""
        return False, False, "%s: %s" % (type(exc).__name__, exc)

    def _retry_after(self, exc):
        """The Retry-After header of a failed request (None if none)."""
        return None


class OpenAIBackend(ChatBackend):
    """The openai client (OpenAI or an OpenAI-compatible ``base_url``)."""

    kind = "openai"

    def __init__(self, settings, sleep=time.sleep, environ=None):
        super(OpenAIBackend, self).__init__(settings, sleep)
        try:
            import openai
        except ImportError as e:
            raise ConfigError("backend openai needs the openai package (tools/requirements.txt): %s" % e)
        self._openai = openai
        key = settings.resolve_api_key(environ)
        try:
            self._client = openai.OpenAI(
                api_key=key, base_url=settings.base_url or None, timeout=float(settings.timeout), max_retries=0
            )
        except Exception as e:  # noqa: BLE001 - the openai client raises many types; all are a config error here
            raise ConfigError("cannot create the openai client: %s" % e)

    def _request(self, messages, images, json_mode):
        s = self.settings
        urls = [image_data_url(im, s.image_format, s.image_max_side) for im in (images or [])]
        kwargs = dict(
            model=s.model,
            messages=_attach_images_openai(messages, urls),
            temperature=float(s.temperature),
            max_tokens=int(s.max_tokens),
        )
        if json_mode:
            kwargs["response_format"] = {"type": "json_object"}
        resp = self._client.chat.completions.create(**kwargs)
        if not resp.choices:
            raise BackendError("%s returned no choices" % self.label)
        return resp.choices[0].message.content or ""

    def _classify(self, exc):
        o = self._openai
        if isinstance(exc, o.APITimeoutError):
            return True, True, "timeout after %.1f s" % self.settings.timeout
        if isinstance(exc, o.APIConnectionError):
            return True, False, "connection error (%s)" % exc
        if isinstance(exc, o.APIStatusError):
            code = getattr(exc, "status_code", 0) or 0
            transient = code == 429 or code >= 500
            return transient, False, "HTTP %d%s" % (code, " (rate limited)" if code == 429 else "")
        return False, False, "%s: %s" % (type(exc).__name__, exc)

    def _retry_after(self, exc):
        response = getattr(exc, "response", None)
        headers = getattr(response, "headers", None)
        return headers.get("retry-after") if headers is not None else None


class _HttpStatus(Exception):
    def __init__(self, code, body, retry_after=None):
        super(_HttpStatus, self).__init__("HTTP %d" % code)
        self.code = code
        self.body = body
        self.retry_after = retry_after


class OllamaBackend(ChatBackend):
    """Ollama's native chat API ``POST <base_url>/api/chat`` (default http://localhost:11434)."""

    kind = "ollama"
    default_url = "http://localhost:11434"

    def _request(self, messages, images, json_mode):
        s = self.settings
        msgs = [dict(m) for m in messages]
        if images:
            b64 = [image_base64(im, s.image_format, s.image_max_side) for im in images]
            for i in range(len(msgs) - 1, -1, -1):
                if msgs[i]["role"] == "user":
                    msgs[i]["images"] = b64
                    break
            else:
                raise BackendError("images given but no user message to attach them to")
        options = {"temperature": float(s.temperature), "num_predict": int(s.max_tokens)}
        if s.top_k:
            options["top_k"] = int(s.top_k)
        body = {"model": s.model, "messages": msgs, "stream": False, "options": options}
        if json_mode:
            body["format"] = "json"
        base = (s.base_url or self.default_url).rstrip("/")
        if base.endswith("/v1"):
            base = base[:-3]
        req = urllib.request.Request(
            base + "/api/chat",
            data=json.dumps(body).encode("utf-8"),
            headers={"Content-Type": "application/json"},
            method="POST",
        )
        try:
            with urllib.request.urlopen(req, timeout=float(s.timeout)) as r:
                payload = r.read()
        except urllib.error.HTTPError as e:
            raise _HttpStatus(e.code, e.read()[:500], e.headers.get("Retry-After") if e.headers else None)
        try:
            data = json.loads(payload.decode("utf-8"))
            return data["message"]["content"]
        except (ValueError, KeyError, TypeError):
            raise BackendError("%s: unexpected answer format" % self.label)

    def _classify(self, exc):
        import socket

        if isinstance(exc, _HttpStatus):
            return exc.code == 429 or exc.code >= 500, False, "HTTP %d" % exc.code
        if isinstance(exc, (socket.timeout, TimeoutError)) or "timed out" in str(exc):
            return True, True, "timeout after %.1f s" % self.settings.timeout
        if isinstance(exc, (urllib.error.URLError, ConnectionError, OSError)):
            return True, False, "connection error (%s)" % exc
        return False, False, "%s: %s" % (type(exc).__name__, exc)

    def _retry_after(self, exc):
        return exc.retry_after if isinstance(exc, _HttpStatus) else None


def make_backend(settings, sleep=time.sleep, environ=None):
    """The chat backend of a role's settings, or None for ``offline`` (the role classes
    then use their deterministic implementation). Raises ConfigError (e.g. missing key)."""
    if settings.backend == "offline":
        return None
    if settings.backend == "openai":
        return OpenAIBackend(settings, sleep=sleep, environ=environ)
    if settings.backend == "ollama":
        return OllamaBackend(settings, sleep=sleep)
    raise ConfigError("unknown backend %r" % settings.backend)


class RoleClient(object):
    """Base of the three role classes (goal selector, event descriptor, emotion evaluator):
    ``config`` (default: load_config()) gives the role's settings; ``backend`` is a chat
    backend to use instead of the configured one (tests), None from ``make_backend`` means
    the role's offline implementation."""

    ROLE = ""  # the role's section in the config
    OFFLINE_NAME = ""  # label of the role's offline implementation

    def __init__(self, config=None, backend=None):
        self.config = config if config is not None else load_config()
        self.settings = self.config.role(self.ROLE)
        self.backend = backend if backend is not None else make_backend(self.settings)

    @property
    def label(self):
        """The backend's model label, or the offline implementation's name."""
        return self.OFFLINE_NAME if self.backend is None else self.backend.label
