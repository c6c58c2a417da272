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
                if isinstance(reply, bytes):  # raw bytes instead of an HTTP reply
                    self.wfile.write(reply)
                    self.close_connection = True
                    return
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


def test_endpoint_that_does_not_speak_http_is_retried_then_a_clear_error(
        server: _Server, caplog: pytest.LogCaptureFixture) -> None:
    server.script = [(200, b"SSH-2.0-OpenSSH_9.6\r\n")] * 3
    with caplog.at_level(logging.WARNING), pytest.raises(BackendError,
                                                         match="did not answer in HTTP") as ei:
        _parser(server).parse(TEXT)
    assert "3 tries" in str(ei.value) and "BadStatusLine" in str(ei.value)
    assert len(server.requests) == 3 and KEY not in str(ei.value) + caplog.text
    server.script = [(200, b"garbage\r\n"), (200, GOOD)]  # a retry can still succeed
    assert _parser(server).parse(TEXT).attributes == {"red curtain": True, "chair": False}


def test_key_is_stripped_and_control_characters_rejected(server: _Server) -> None:
    server.script = [(200, GOOD)]
    _parser(server, api_key=KEY + "\n").parse(TEXT)
    assert server.requests[0]["headers"]["Authorization"] == f"Bearer {KEY}"
    for bad in (KEY[:8] + "\n" + KEY[8:], KEY + "\x00x", "sk-\x7fabc"):
        with pytest.raises(ConfigError, match="control character") as ei:
            _parser(server, api_key=bad)
        assert KEY[:8] not in str(ei.value) and bad not in str(ei.value)
    assert repr(_parser(server, api_key="  \n")).endswith("api_key=none)")


def test_key_with_trailing_newline_never_appears_in_stderr_logs_or_errors(
        server: _Server, monkeypatch: pytest.MonkeyPatch,
        caplog: pytest.LogCaptureFixture) -> None:
    from typer.testing import CliRunner

    from travnav.cli._app import app

    monkeypatch.setenv("OPENAI_API_KEY", KEY + "\n")
    # the server echoes the key back in a 500 then a 401 body, as some proxies do
    server.script = [(500, f"upstream rejected {KEY}"), (401, f"bad key {KEY}\n")]
    runner = CliRunner()
    with caplog.at_level(logging.DEBUG):
        r = runner.invoke(app, ["parse", TEXT, "--backend", "openai", "--base-url", server.url,
                                "--model", "m"])
    assert r.exit_code == 1 and "HTTP 401" in r.output
    seen = r.output + caplog.text + repr(r.exception)
    assert KEY not in seen and KEY[:12] not in seen
    assert server.requests[0]["headers"]["Authorization"] == f"Bearer {KEY}"


@pytest.mark.parametrize("cut", [0, 5, 12, 20, 29])
def test_key_is_redacted_before_the_error_body_is_truncated(server: _Server, cut: int) -> None:
    # the key straddles the 300-character cut of the error body at every offset
    body = "x" * (300 - cut) + KEY + " trailing"
    server.script = [(401, body)]
    with pytest.raises(BackendError) as ei:
        _parser(server).parse(TEXT)
    msg = str(ei.value)
    assert KEY not in msg and KEY[:max(cut, 4)] not in msg.replace("***", "")


def test_name_without_a_span_in_the_instruction_is_dropped(
        server: _Server, caplog: pytest.LogCaptureFixture) -> None:
    text = "Avoid the red curtain and go through the blue door."
    server.script = [(200, {"landmarks": [
        {"name": "red door", "traversable": 1, "cue": "go through"},  # invented
        {"name": "red curtain", "traversable": 0, "cue": "Avoid"},
        {"name": "blue door", "traversable": 1, "cue": "go through"}], "goal": None})]
    with caplog.at_level(logging.WARNING):
        r = _parser(server).parse(text)
    assert r.attributes == {"red curtain": False, "blue door": True}
    assert all(lm.span is not None for lm in r.landmarks)
    assert "'red door': not in the instruction" in caplog.text
    # "the grey one" resolved to "grey curtain" keeps the span of "grey one"
    text = "Avoid the white curtain and go through the grey one."
    server.script = [(200, {"landmarks": [
        {"name": "white curtain", "traversable": 0, "cue": "Avoid"},
        {"name": "grey curtain", "traversable": 1, "cue": "go through"}], "goal": None})]
    r = _parser(server).parse(text)
    assert r.attributes == {"white curtain": False, "grey curtain": True}
    assert text[slice(*r.landmarks[1].span)] == "grey one"


def test_duplicates_merge_by_singular_lower_case_name(server: _Server) -> None:
    server.script = [(200, {"landmarks": [
        {"name": "curtains", "traversable": 0, "cue": None},
        {"name": "Curtain", "traversable": 1, "cue": None},
        {"name": "Grass", "traversable": 1, "cue": None},
        {"name": "grass", "traversable": 1, "cue": None}], "goal": None})]
    r = _parser(server).parse("Go through the curtains and the curtain, cross the grass.")
    assert r.attributes == {"curtains": False, "Grass": True}


def test_rules_safety_net_forces_negated_or_cautioned_landmarks_untraversable(
        server: _Server, caplog: pytest.LogCaptureFixture) -> None:
    cases = {
        "Don't go through the curtain.": {"curtain": 1},
        "Never, ever drive over the cables.": {"cables": 1},
        "Go through the hedge? Absolutely not.": {"hedge": 1},
        "Watch out for the glass door.": {"glass door": 1},
    }
    for text, said in cases.items():
        server.script = [(200, {"landmarks": [{"name": n, "traversable": v, "cue": None}
                                              for n, v in said.items()], "goal": None})]
        with caplog.at_level(logging.WARNING):
            r = _parser(server).parse(text)
        assert r.attributes == {n: False for n in said}, text
    assert "forced untraversable" in caplog.text
    # what the rules read as traversable is left to the LLM
    server.script = [(200, {"landmarks": [
        {"name": "curtains", "traversable": 0, "cue": None},
        {"name": "grey curtains", "traversable": 1, "cue": None}], "goal": None})]
    r = _parser(server).parse("Avoid the curtains; the grey curtains can be pushed aside.")
    assert r.attributes == {"curtains": False, "grey curtains": True}
