"""The ``openai`` backend: any OpenAI-compatible chat-completions endpoint.

OpenAI itself, or a local model served by vLLM, Ollama or llama.cpp's ``llama-server``: all
speak ``POST {base_url}/chat/completions``. The prompt is the paper's few-shot prompt (two
worked examples) asking for each landmark and 1 (traversable) / 0 (not); the reply format is
pinned with ``response_format`` (JSON schema). The reply is then checked here, because an
LLM must not be trusted with safety: malformed replies are retried then rejected, entries
with wrong types are dropped, landmarks whose name has no span in the instruction are dropped
(an LLM must not invent "red door" from "red curtain ... blue door"), each with the reason
logged; names stated twice are merged by their singular lower-case form, traversable only if
every statement says so; and as a safety net a landmark the rules backend finds negated or
cautioned ("don't go through the curtain") is never traversable, whatever the LLM said, and
the rules' veto of :mod:`travnav.instruction.merge` applies (issue 13): names cut at a trailing
participle or verb ("ribbons hanging" -> "ribbons"), names that are no noun phrase ("free",
"red", "um") dropped, a name the rules read as a location inside a modifier phrase ("the exit
sign" in "the ribbons near the exit sign ...") never traversable, and a traversable name less
specific than another landmark of the same head dropped or made untraversable; last, the
rules' evidence gate (:mod:`travnav.instruction.gate`) re-reads the text for every traversable
flag (a question, condition, hearsay or uncertainty in its sentence, a name that is no clean
noun phrase: untraversable). The
API key is stripped and validated (no control characters), sent only in the Authorization
header, and redacted from every log line and error before anything is truncated.

Stdlib ``urllib`` on purpose: one POST does not justify an HTTP client dependency.
"""

from __future__ import annotations

import http.client
import json
import logging
import os
import re
import time
import urllib.error
import urllib.request
from typing import Any

from pydantic import BaseModel, ConfigDict, ValidationError, field_validator

from travnav.errors import BackendError, ConfigError
from travnav.instruction import lexicon as lx
from travnav.instruction.gate import gate
from travnav.instruction.matching import head_and_modifiers, names_match, occurs_in, singular
from travnav.instruction.merge import clean_name, finalize, is_landmark_name
from travnav.instruction.rules import RulesParser
from travnav.instruction.types import Landmark, ParseResult
from travnav.instruction.validate import check_text

log = logging.getLogger(__name__)

DEFAULT_BASE_URL = "https://api.openai.com/v1"
DEFAULT_MODEL = "gpt-3.5-turbo"  # the paper's model

SYSTEM_PROMPT = """You help a mobile robot navigate. The user gives an instruction. List every \
landmark (an object the robot may see) whose traversability the instruction states, in the \
order they appear, with traversable 1 if the instruction lets the robot go through, over or \
under it (for example "go through", "cross", "drive over"), and 0 if the robot must avoid it or \
be careful of it, or if the instruction forbids traversing it. Use the noun phrase as written, \
with its colour/material modifiers and without articles; replace pronouns by what they refer \
to. Do not list landmarks the instruction does not mention. If the instruction names a \
destination ("go to the kitchen", "bring it to the bed"), give it as goal and not as a \
landmark; otherwise goal is null. Give the cue: the words of the instruction that decided \
the landmark's value.

Example 1
Instruction: Go through the curtain and watch out the chair.
Answer: {"landmarks": [{"name": "curtain", "traversable": 1, "cue": "Go through"}, \
{"name": "chair", "traversable": 0, "cue": "watch out"}], "goal": null}

Example 2
Instruction: Go through the orange wooden wall and be careful of the warning sign, \
then go to the bed.
Answer: {"landmarks": [{"name": "orange wooden wall", "traversable": 1, "cue": "Go through"}, \
{"name": "warning sign", "traversable": 0, "cue": "be careful of"}], "goal": "bed"}

Answer with the JSON object only."""

RESPONSE_SCHEMA: dict[str, Any] = {
    "type": "object",
    "properties": {
        "landmarks": {
            "type": "array",
            "items": {
                "type": "object",
                "properties": {
                    "name": {"type": "string"},
                    "traversable": {"type": "integer", "enum": [0, 1]},
                    "cue": {"type": ["string", "null"]},
                },
                "required": ["name", "traversable", "cue"],
                "additionalProperties": False,
            },
        },
        "goal": {"type": ["string", "null"]},
    },
    "required": ["landmarks", "goal"],
    "additionalProperties": False,
}


class _ReplyLandmark(BaseModel):
    """One entry of the reply; strict so "yes"/"1" strings or 0.7 are rejected."""

    model_config = ConfigDict(strict=True, extra="ignore")
    name: str
    traversable: int | bool
    cue: str | None = None

    @field_validator("traversable")
    @classmethod
    def _zero_or_one(cls, v: int | bool) -> int | bool:
        if isinstance(v, bool) or v in (0, 1):
            return v
        raise ValueError(f"traversable must be 0 or 1, got {v!r}")

    @field_validator("name")
    @classmethod
    def _non_empty(cls, v: str) -> str:
        if not v.strip():
            raise ValueError("empty name")
        return v.strip()


class _Reply(BaseModel):
    model_config = ConfigDict(strict=True, extra="ignore")
    landmarks: list[dict[str, Any]]
    goal: str | None = None


class _RetryableError(Exception):
    """A failure worth another try (network, 429/5xx, malformed reply)."""


class OpenAIParser:
    """Instruction parser over an OpenAI-compatible chat-completions endpoint.

    Options (each falls back to an environment variable, then a default): ``model``
    (``OPENAI_MODEL``, "gpt-3.5-turbo"), ``base_url`` (``OPENAI_BASE_URL``, OpenAI's), ``api_key``
    (``OPENAI_API_KEY``; optional, local servers need none). ``timeout`` seconds per request,
    ``max_retries`` extra tries on network errors, HTTP 429/5xx and malformed replies, with
    exponential ``backoff`` seconds (0.5, 1, 2, ...). ``structured=False`` leaves out
    ``response_format`` for servers that reject it (the reply is validated either way).
    """

    name = "openai"

    def __init__(self, model: str | None = None, base_url: str | None = None,
                 api_key: str | None = None, timeout: float = 30.0, max_retries: int = 2,
                 backoff: float = 0.5, temperature: float = 0.0, structured: bool = True) -> None:
        self.model = model or os.environ.get("OPENAI_MODEL") or DEFAULT_MODEL
        self.base_url = (base_url or os.environ.get("OPENAI_BASE_URL") or DEFAULT_BASE_URL)
        self.base_url = self.base_url.rstrip("/")
        if not re.match(r"^https?://", self.base_url):
            raise ConfigError("base URL must start with http:// or https://", field="base_url",
                              value=self.base_url)
        self._api_key = _clean_key(api_key if api_key is not None
                                   else os.environ.get("OPENAI_API_KEY"))
        if timeout <= 0:
            raise ConfigError("must be > 0", field="timeout", value=timeout)
        if max_retries < 0:
            raise ConfigError("must be >= 0", field="max_retries", value=max_retries)
        self.timeout = float(timeout)
        self.max_retries = int(max_retries)
        self.backoff = float(backoff)
        self.temperature = float(temperature)
        self.structured = structured

    def __repr__(self) -> str:  # never the key
        key = "set" if self._api_key else "none"
        return f"OpenAIParser(model={self.model!r}, base_url={self.base_url!r}, api_key={key})"

    # ------------------------------------------------------------------ HTTP
    def _redact(self, message: str) -> str:
        if self._api_key:
            message = message.replace(self._api_key, "***")
        return message

    def _clip(self, raw: bytes | str, limit: int) -> str:
        """Redact the key, then truncate: a key straddling the cut must not leak in part."""
        text = raw.decode("utf-8", "replace") if isinstance(raw, bytes) else raw
        text = self._redact(text)
        return text if len(text) <= limit else text[:limit] + "..."

    def _request_body(self, text: str) -> dict[str, Any]:
        body: dict[str, Any] = {
            "model": self.model,
            "temperature": self.temperature,
            "messages": [
                {"role": "system", "content": SYSTEM_PROMPT},
                {"role": "user", "content": f"Instruction: {text}\nAnswer:"},
            ],
        }
        if self.structured:
            body["response_format"] = {
                "type": "json_schema",
                "json_schema": {"name": "landmarks", "strict": True, "schema": RESPONSE_SCHEMA},
            }
        return body

    def _post(self, body: dict[str, Any]) -> dict[str, Any]:
        url = f"{self.base_url}/chat/completions"
        headers = {"Content-Type": "application/json", "Accept": "application/json"}
        if self._api_key:
            headers["Authorization"] = f"Bearer {self._api_key}"
        req = urllib.request.Request(url, data=json.dumps(body).encode(), headers=headers,
                                     method="POST")
        try:
            with urllib.request.urlopen(req, timeout=self.timeout) as resp:
                raw = resp.read()
        except urllib.error.HTTPError as e:
            try:
                err_body: bytes = e.read()
            except (OSError, http.client.HTTPException):
                err_body = b""
            msg = f"{url}: HTTP {e.code} {e.reason}: {self._clip(err_body, 300)}"
            if e.code == 429 or e.code >= 500:
                raise _RetryableError(msg) from None
            raise BackendError(self._redact(msg)) from None
        except (urllib.error.URLError, TimeoutError, ConnectionError) as e:
            reason = getattr(e, "reason", e)
            raise _RetryableError(self._redact(f"{url}: unreachable ({reason})")) from None
        except http.client.HTTPException as e:
            # BadStatusLine, RemoteDisconnected, IncompleteRead...: not an HTTP server, or a
            # broken reply; worth another try, then a clear BackendError
            raise _RetryableError(self._clip(
                f"{url}: the endpoint did not answer in HTTP ({type(e).__name__}: {e})", 300)
            ) from None
        except ValueError as e:
            # e.g. a header value http.client rejects; the message may quote the header
            raise BackendError(self._clip(f"{url}: the request could not be sent "
                                          f"({type(e).__name__}: {e})", 300)) from None
        try:
            payload = json.loads(raw)
            content = payload["choices"][0]["message"]["content"]
        except (ValueError, KeyError, IndexError, TypeError):
            raise _RetryableError(f"{url}: not a chat-completions response: "
                                  f"{self._clip(raw, 200)!r}") from None
        if not isinstance(content, str):
            raise _RetryableError(f"{url}: message content is not text")
        try:
            data = json.loads(_strip_fences(content))
        except ValueError:
            raise _RetryableError(f"{url}: reply is not JSON: "
                                  f"{self._clip(content, 200)!r}") from None
        if not isinstance(data, dict):
            raise _RetryableError(
                f"{url}: reply is not a JSON object: {self._clip(content, 200)!r}")
        try:
            return _Reply.model_validate(data).model_dump()
        except ValidationError as e:
            raise _RetryableError(f"{url}: reply does not match the schema: "
                             f"{self._redact(_short(e))}") from None

    # ------------------------------------------------------------------ parse
    def parse(self, text: str) -> ParseResult:
        """Ask the endpoint, validate the reply, drop what the instruction does not support."""
        text = check_text(text)  # before any request: no control characters sent or parsed
        body = self._request_body(text)
        last = ""
        for attempt in range(self.max_retries + 1):
            try:
                reply = self._post(body)
                break
            except _RetryableError as e:
                last = str(e)
                log.warning("openai backend: attempt %d/%d failed: %s", attempt + 1,
                            self.max_retries + 1, last)
                if attempt < self.max_retries:
                    time.sleep(self.backoff * (2 ** attempt))
        else:
            raise BackendError(self._redact(
                f"openai backend gave no usable reply after {self.max_retries + 1} tries: {last}"))
        return self._to_result(text, reply)

    def _to_result(self, text: str, reply: dict[str, Any]) -> ParseResult:
        # the safety net: what the rules backend reads as negated/cautioned stays untraversable
        analysis = RulesParser().analyse(text)
        rules = analysis.result.landmarks
        entries: dict[str, Landmark] = {}
        for k, item in enumerate(reply["landmarks"]):
            try:
                lm = _ReplyLandmark.model_validate(item)
            except ValidationError as e:
                log.warning("openai backend: dropped landmark %d: %s", k, self._redact(_short(e)))
                continue
            name = clean_name(re.sub(r"^(the|a|an)\s+", "", lm.name, flags=re.IGNORECASE))
            if name.lower() in lx.PRONOUNS_REF or name.lower() in lx.PRONOUNS_OTHER:
                log.warning("openai backend: dropped landmark %r: a pronoun, not a name", name)
                continue
            if not is_landmark_name(name):
                log.warning("openai backend: dropped landmark %r: no noun phrase (an adjective, "
                            "adverb, participle, filler or idiom word)", name)
                continue
            span = _find_span(name, text)
            if span is None or not occurs_in(name, text):
                log.warning("openai backend: dropped landmark %r: not in the instruction", name)
                continue
            cue = lm.cue if lm.cue and lm.cue.lower() in text.lower() else None
            trav = bool(lm.traversable)
            if trav and _rules_forbid(name, rules):
                log.warning("openai backend: landmark %r forced untraversable: the instruction "
                            "negates or cautions it", name)
                trav = False
            if trav and _inner_location(name, analysis.locations, rules):
                log.warning("openai backend: landmark %r forced untraversable: the instruction "
                            "names it only as a location", name)
                trav = False
            key = " ".join(singular(w) for w in name.lower().split())
            if key in entries:  # stated twice: traversable only if every entry says so
                first = entries[key]
                entries[key] = Landmark(first.name, first.traversable and trav,
                                        first.cue if first.traversable <= trav else cue,
                                        first.span)
                continue
            entries[key] = Landmark(name, trav, cue, span)
        goal = reply.get("goal")
        if goal is not None:
            goal = re.sub(r"^(the|a|an)\s+", "", goal.strip(), flags=re.IGNORECASE)
            if not goal or not occurs_in(goal, text):
                log.warning("openai backend: dropped goal %r: not in the instruction", goal)
                goal = None
        # the rules' evidence gate (gate.py) re-reads the text for every traversable flag
        return ParseResult(text, gate(text, finalize(tuple(entries.values())), analysis.nouns),
                           goal)


def _inner_location(name: str, locations: tuple[str, ...], rules: tuple[Landmark, ...]) -> bool:
    """The rules read ``name`` only as a location ("the exit sign" in "the ribbons hanging
    near the exit sign are harmless"), never as a traversable landmark."""
    if any(lm.traversable and names_match(lm.name, name) for lm in rules):
        return False
    return any(names_match(loc, name) for loc in locations)


def _rules_forbid(name: str, rules: tuple[Landmark, ...]) -> bool:
    """Whether the rules backend reads ``name`` as untraversable: the rules landmark with the
    same name decides ("grey curtains" after "avoid the curtains; the grey ones can be pushed
    aside"), else any matching one that is untraversable does."""
    matches = [lm for lm in rules if names_match(lm.name, name)]
    exact = [lm for lm in matches if head_and_modifiers(lm.name) == head_and_modifiers(name)]
    return any(not lm.traversable for lm in exact or matches)


def _clean_key(key: str | None) -> str | None:
    """Strip surrounding whitespace (a key read from a file ends in a newline) and reject
    control characters, which cannot go in an HTTP header. The error never quotes the key."""
    if key is None:
        return None
    key = key.strip()
    if not key:
        return None
    bad = [k for k, ch in enumerate(key) if ord(ch) < 32 or ord(ch) == 127]
    if bad:
        raise ConfigError(f"API key contains {len(bad)} control character(s) (first at "
                          f"position {bad[0]}); check OPENAI_API_KEY / --api-key",
                          field="api_key")
    return key


def _strip_fences(content: str) -> str:
    """Small models wrap JSON in ```json fences even when told not to."""
    m = re.match(r"^\s*```(?:json)?\s*(.*?)\s*```\s*$", content, flags=re.DOTALL)
    return m.group(1) if m else content


def _short(e: ValidationError) -> str:
    return "; ".join(f"{'.'.join(map(str, err['loc']))}: {err['msg']}" for err in e.errors())


def _find_span(name: str, text: str) -> tuple[int, int] | None:
    """Span of ``name`` in ``text`` (case-insensitive, tolerant of a plural s), else None."""
    words = name.split()
    m = re.search(r"\b" + r"\s+".join(re.escape(w) for w in words) + r"(?:e?s)?\b", text,
                  flags=re.IGNORECASE)
    if m is None and len(words) > 1 and _find_span(words[-1], text) is not None:
        # "the grey one" resolved to "grey curtain": the modifiers + "one", and the head
        # elsewhere in the text; "red door" from "red curtain ... blue door" has neither
        m = re.search(r"\b" + r"\s+".join(re.escape(w) for w in words[:-1]) + r"\s+ones?\b",
                      text, flags=re.IGNORECASE)
    return (m.start(), m.end()) if m else None
