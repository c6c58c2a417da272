"""The openai backend against a real local HTTP server that speaks chat completions."""

from __future__ import annotations

import json
import logging
import socket
import threading
import time
from collections.abc import Iterator
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

import pytest

from travnav.errors import BackendError, ConfigError
from travnav.instruction import get_parser
from travnav.instruction.openai_backend import OpenAIParser

KEY = "sk-test-SECRET-0123456789abcdef"


class _Server:
    """Scripted replies, one per request: (status, body) where body is a dict (a chat
    completion whose content is that dict, or raw text when it is a str), or "sleep"."""

    def __init__(self) -> None:
        self.script: list[tuple[int, object]] = []
        self.requests: list[dict] = []
        server = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self) -> None:
                length = int(self.headers.get("Content-Length", 0))
                body = json.loads(self.rfile.read(length))
                server.requests.append({"path": self.path, "headers": dict(self.headers),
                                        "body": body})
                status, reply = server.script.pop(0) if server.script else (500, "no script")
                if reply == "sleep":
                    time.sleep(1.0)
                    status, reply = 200, {"landmarks": [], "goal": None}
                if isinstance(reply, dict):
                    payload = json.dumps({"id": "x", "object": "chat.completion", "choices": [
                        {"index": 0, "message": {"role": "assistant",
                                                 "content": json.dumps(reply)}}]})
                elif isinstance(reply, tuple):  # raw content string
                    payload = json.dumps({"choices": [{"message": {"content": reply[0]}}]})
                else:
                    payload = str(reply)
                data = payload.encode()
                try:
                    self.send_response(status)
                    self.send_header("Content-Type", "application/json")
                    self.send_header("Content-Length", str(len(data)))
                    self.end_headers()
                    self.wfile.write(data)
                except (BrokenPipeError, ConnectionResetError):
                    pass

            def log_message(self, *args: object) -> None:
                pass

        self.httpd = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.httpd.server_address[1]}/v1"
        self.thread = threading.Thread(target=self.httpd.serve_forever, daemon=True)
        self.thread.start()

    def close(self) -> None:
        self.httpd.shutdown()
        self.httpd.server_close()


@pytest.fixture
def server() -> Iterator[_Server]:
    s = _Server()
    yield s
    s.close()


def _parser(server: _Server, **kw: object) -> OpenAIParser:
    opts: dict = {"base_url": server.url, "api_key": KEY, "model": "test-model", "timeout": 5,
                  "max_retries": 2, "backoff": 0.01}
    opts.update(kw)
    return get_parser("openai", **opts)


TEXT = "Go through the red curtain and watch out for the chair, then go to the bed."
GOOD = {"landmarks": [{"name": "red curtain", "traversable": 1, "cue": "Go through"},
                      {"name": "chair", "traversable": 0, "cue": "watch out for"}],
        "goal": "bed"}


def test_good_reply_and_request_shape(server: _Server) -> None:
    server.script = [(200, GOOD)]
    r = _parser(server).parse(TEXT)
    assert r.attributes == {"red curtain": True, "chair": False}
    assert r.goal == "bed"
    assert [lm.cue for lm in r.landmarks] == ["Go through", "watch out for"]
    assert TEXT[slice(*r.landmarks[0].span)] == "red curtain"
    req = server.requests[0]
    assert req["path"] == "/v1/chat/completions"
    assert req["headers"]["Authorization"] == f"Bearer {KEY}"
    body = req["body"]
    assert body["model"] == "test-model" and body["temperature"] == 0.0
    assert body["response_format"]["type"] == "json_schema"
    system = body["messages"][0]["content"]
    assert "Go through the curtain and watch out the chair." in system  # paper's Example 1
    assert "orange wooden wall" in system  # Example 2
    assert TEXT in body["messages"][1]["content"]


def test_invented_and_pronoun_landmarks_are_dropped_and_logged(
        server: _Server, caplog: pytest.LogCaptureFixture) -> None:
    server.script = [(200, {"landmarks": [
        {"name": "the curtain", "traversable": 1, "cue": "go thru"},
        {"name": "glass door", "traversable": 1, "cue": None},  # not in the text
        {"name": "it", "traversable": 1, "cue": None},
        {"name": "chair", "traversable": "yes", "cue": None},  # wrong type
        {"name": "chair", "traversable": 0.5, "cue": None},  # not 0/1
    ], "goal": "moon"})]
    with caplog.at_level(logging.WARNING):
        r = _parser(server).parse("Go through the curtain and mind the chair.")
    assert r.attributes == {"curtain": True}
    assert r.landmarks[0].cue is None  # "go thru" does not occur in the text
    assert r.goal is None
    text = caplog.text
    assert "'glass door': not in the instruction" in text
    assert "a pronoun" in text and "dropped goal 'moon'" in text
    assert "dropped landmark 3" in text and "dropped landmark 4" in text
    assert KEY not in text


def test_repeated_name_is_traversable_only_if_every_entry_says_so(server: _Server) -> None:
    server.script = [(200, {"landmarks": [{"name": "curtain", "traversable": 1, "cue": None},
                                          {"name": "curtain", "traversable": 0, "cue": None}],
                            "goal": None})]
    assert _parser(server).parse("the curtain, the curtain").attributes == {"curtain": False}


def test_malformed_then_good_is_retried(server: _Server,
                                        caplog: pytest.LogCaptureFixture) -> None:
    server.script = [(200, ("this is not json",)), (503, "busy"), (200, ("```json\n"
                     + json.dumps(GOOD) + "\n```",))]
    with caplog.at_level(logging.WARNING):
        r = _parser(server).parse(TEXT)
    assert r.attributes == {"red curtain": True, "chair": False}
    assert len(server.requests) == 3
    assert "not JSON" in caplog.text and "HTTP 503" in caplog.text


def test_always_bad_reply_raises_backend_error(server: _Server) -> None:
    server.script = [(200, {"wrong": 1})] * 3
    with pytest.raises(BackendError, match="does not match the schema") as ei:
        _parser(server).parse(TEXT)
    assert "3 tries" in str(ei.value) and KEY not in str(ei.value)
    assert len(server.requests) == 3


def test_auth_error_is_not_retried_and_key_is_redacted(server: _Server) -> None:
    server.script = [(401, json.dumps({"error": f"invalid key {KEY}"}))]
    with pytest.raises(BackendError, match="HTTP 401") as ei:
        _parser(server).parse(TEXT)
    assert KEY not in str(ei.value) and "***" in str(ei.value)
    assert len(server.requests) == 1


def test_unreachable_endpoint(caplog: pytest.LogCaptureFixture) -> None:
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    p = OpenAIParser(base_url=f"http://127.0.0.1:{port}/v1", api_key=KEY, max_retries=1,
                     backoff=0.01, timeout=2)
    with caplog.at_level(logging.WARNING), pytest.raises(BackendError, match="unreachable") as ei:
        p.parse(TEXT)
    assert f"127.0.0.1:{port}" in str(ei.value)
    assert KEY not in str(ei.value) and KEY not in caplog.text and KEY not in repr(p)


def test_timeout(server: _Server) -> None:
    server.script = [(200, "sleep")]
    with pytest.raises(BackendError, match=r"unreachable|timed out"):
        _parser(server, timeout=0.2, max_retries=0).parse(TEXT)


def test_env_vars_and_no_key(server: _Server, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("OPENAI_BASE_URL", server.url)
    monkeypatch.setenv("OPENAI_MODEL", "llama3.2")
    monkeypatch.delenv("OPENAI_API_KEY", raising=False)
    server.script = [(200, GOOD)]
    r = get_parser("openai", structured=False).parse(TEXT)
    assert r.attributes == {"red curtain": True, "chair": False}
    req = server.requests[0]
    assert "Authorization" not in req["headers"]
    assert req["body"]["model"] == "llama3.2" and "response_format" not in req["body"]
    monkeypatch.setenv("OPENAI_API_KEY", KEY)
    server.script = [(200, GOOD)]
    get_parser("openai").parse(TEXT)
    assert server.requests[1]["headers"]["Authorization"] == f"Bearer {KEY}"


def test_bad_options() -> None:
    with pytest.raises(ConfigError, match="base_url"):
        OpenAIParser(base_url="localhost:8080")
    with pytest.raises(ConfigError, match="timeout"):
        OpenAIParser(base_url="http://x", timeout=0)
