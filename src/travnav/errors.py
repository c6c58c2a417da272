"""travnav's own error types.

Every error a user can cause by bad input is a :class:`TravnavError` whose message says
what is wrong and where (file, field, value), in the spirit of ``rosbags``' strict errors.
"""

from __future__ import annotations

from typing import Any


class TravnavError(Exception):
    """Base class of every error travnav raises on purpose."""


class InputError(TravnavError, ValueError):
    """Bad input: wrong shape, NaN where a number is needed, a value out of range."""


class ConfigError(TravnavError, ValueError):
    """A configuration or data file (YAML, PGM, scenario) is malformed.

    ``source`` names the file, ``field`` the key and ``value`` the offending value, so the
    message reads ``map.yaml: field 'resolution': must be > 0, got -1``.
    """

    def __init__(self, message: str, *, source: str | None = None, field: str | None = None,
                 value: object = None) -> None:
        self.message = message
        self.source = source
        self.field = field
        self.value = value
        parts = []
        if source:
            parts.append(str(source))
        if field:
            parts.append(f"field {field!r}")
        prefix = ": ".join(parts)
        text = f"{prefix}: {message}" if prefix else message
        if value is not None:
            text += f" (got {value!r})"
        super().__init__(text)


class ModelNotFoundError(TravnavError, FileNotFoundError):
    """An optional model (weights, tokenizer) is not on disk; says what and how to get it."""


class BackendError(TravnavError, RuntimeError):
    """A backend (LLM endpoint, speech recogniser, detector) failed or is unreachable."""


class MessageError(TravnavError, ValueError):
    """A ROS message or recording is malformed or unusable (an unknown encoding, a field of the
    wrong size, a truncated bag); the message names the topic, stamp and field where known."""


class TransformError(TravnavError, LookupError):
    """A transform cannot be looked up at the asked time; ``reason`` is a short machine-readable
    word (``unknown_frame``, ``not_connected``, ``too_old``, ``in_future``, ``invalid``) that
    callers count skips by."""

    def __init__(self, message: str, *, reason: str) -> None:
        self.reason = reason
        super().__init__(message)


class TravnavWarning(UserWarning):
    """A setting that is accepted but likely wrong (a map file that does not cover the room,
    LiDAR noise that can clear wall cells): issued with :func:`warnings.warn`, shown once by
    the CLI as ``travnav: warning: ...``."""


class FieldValueError(ValueError):
    """Raised inside a pydantic validator that checks several fields, to name the one at
    fault: :func:`config_error_from_validation` reports ``field`` and ``value``."""

    def __init__(self, message: str, field: str, value: object = None) -> None:
        super().__init__(message)
        self.message = message
        self.field = field
        self.value = value


def config_error_from_validation(exc: Any, *, source: str | None = None,
                                 prefix: str | None = None) -> ConfigError:
    """A pydantic ``ValidationError`` as the ConfigError travnav raises everywhere: the first
    error's dotted field (under ``prefix``), its message and value, and how many more there
    are. A model validator that raises a ``ValueError`` carrying ``field``/``message``/``value``
    attributes (as :class:`travnav.sim.scenario.FieldError`) names that field instead of the
    enclosing model. Duck-typed so this module does not import pydantic."""
    errors = exc.errors()
    err = errors[0] if errors else {}
    loc = ".".join(str(p) for p in err.get("loc", ())) or None
    count = exc.error_count()
    more = f" (and {count - 1} more errors)" if count > 1 else ""
    cause = (err.get("ctx") or {}).get("error")
    cause_field = getattr(cause, "field", None)
    sub: str | None
    if isinstance(cause, ValueError) and isinstance(cause_field, str):
        sub = ".".join(x for x in (loc, cause_field) if x)
        message = str(getattr(cause, "message", cause))
        value = getattr(cause, "value", None)
    else:
        sub = loc
        message = str(err.get("msg", "invalid value")).removeprefix("Value error, ")
        value = err.get("input") if loc else None
    field = ".".join(x for x in (prefix, sub) if x) or None
    return ConfigError(message + more, source=source, field=field, value=value)
