"""travnav's own error types.

Every error a user can cause by bad input is a :class:`TravnavError` whose message says
what is wrong and where (file, field, value), in the spirit of ``rosbags``' strict errors.
"""

from __future__ import annotations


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
