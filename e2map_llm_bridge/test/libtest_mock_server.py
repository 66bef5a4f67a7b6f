"""A local mock of an OpenAI-compatible (and Ollama-native) chat server for the tests.

Runs http.server in a daemon thread on 127.0.0.1, port 0 (a free port). Each request is
recorded (path, headers, JSON body) and answered with the next scripted reply:

* ``("text", "...")``: a chat completion whose message content is the text;
* ``("status", code)``: an HTTP error with an OpenAI-style error body (429 and 503 with
  ``Retry-After: 0``, or ``("status", code, retry_after)`` for another value);
* ``("sleep", seconds, "...")``: waits, then answers the text (to provoke timeouts).

When the script is empty the last reply is repeated. `port` 0 = a free port.
"""

import json
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer


class MockChatServer(object):
    def __init__(self, replies=None, port=0):
        self.replies = list(replies or [("text", "ok")])
        self.requests = []
        self._lock = threading.Lock()
        owner = self

        class Handler(BaseHTTPRequestHandler):
            protocol_version = "HTTP/1.1"

            def log_message(self, *args):
                pass

            def do_POST(self):
                n = int(self.headers.get("Content-Length") or 0)
                raw = self.rfile.read(n)
                try:
                    body = json.loads(raw.decode("utf-8"))
                except ValueError:
                    body = None
                with owner._lock:
                    owner.requests.append(
                        {"path": self.path, "headers": {k.lower(): v for k, v in self.headers.items()}, "body": body}
                    )
                    reply = owner.replies.pop(0) if len(owner.replies) > 1 else owner.replies[0]
                kind = reply[0]
                if kind == "sleep":
                    time.sleep(reply[1])
                    reply = ("text", reply[2])
                    kind = "text"
                if kind == "status":
                    payload = json.dumps(
                        {"error": {"message": "mock error %d" % reply[1], "type": "server_error", "code": None}}
                    ).encode("utf-8")
                    self.send_response(reply[1])
                    if reply[1] in (429, 503):
                        self.send_header("Retry-After", str(reply[2]) if len(reply) > 2 else "0")
                    self.send_header("Content-Type", "application/json")
                    self.send_header("Content-Length", str(len(payload)))
                    self.end_headers()
                    self.wfile.write(payload)
                    return
                text = reply[1]
                model = (body or {}).get("model", "mock")
                if self.path.endswith("/api/chat"):
                    out = {"model": model, "message": {"role": "assistant", "content": text}, "done": True}
                else:
                    out = {
                        "id": "chatcmpl-mock",
                        "object": "chat.completion",
                        "created": 0,
                        "model": model,
                        "choices": [
                            {"index": 0, "finish_reason": "stop", "message": {"role": "assistant", "content": text}}
                        ],
                        "usage": {"prompt_tokens": 1, "completion_tokens": 1, "total_tokens": 2},
                    }
                payload = json.dumps(out).encode("utf-8")
                try:
                    self.send_response(200)
                    self.send_header("Content-Type", "application/json")
                    self.send_header("Content-Length", str(len(payload)))
                    self.end_headers()
                    self.wfile.write(payload)
                except (BrokenPipeError, ConnectionResetError):
                    pass  # the client gave up (timeout)

        self.httpd = ThreadingHTTPServer(("127.0.0.1", port), Handler)
        self.httpd.daemon_threads = True
        self.port = self.httpd.server_address[1]
        self.thread = threading.Thread(target=self.httpd.serve_forever, kwargs={"poll_interval": 0.05})
        self.thread.daemon = True

    @property
    def base_url(self):
        return "http://127.0.0.1:%d/v1" % self.port

    @property
    def root_url(self):
        return "http://127.0.0.1:%d" % self.port

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.httpd.shutdown()
        self.httpd.server_close()
        self.thread.join(5)
