"""travnav's own error types.

Every error a user can cause by bad input is a :class:`TravnavError` whose message says
what is wrong and where (file, field, value), in the spirit of ``rosbags``' strict errors.
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import field as dataclasses_field
from typing import Any, TypeVar, cast, dataclass_transform, overload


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
        # a FieldValueError, or a nested config's ConfigError: its own field, dotted
        sub = ".".join(x for x in (loc, cause_field) if x)
        message = str(getattr(cause, "message", cause))
        value = getattr(cause, "value", None)
        origin = getattr(cause, "source", None)
        if isinstance(cause, ConfigError) and origin and not origin.isidentifier():
            message = f"{origin}: {message}"  # a spec or file, not the nested class's name
    elif isinstance(cause, TravnavError):  # a nested check's own error says it all
        sub, message, value = loc, " ".join(str(cause).split()), None
    else:
        sub = loc
        message = str(err.get("msg", "invalid value")).removeprefix("Value error, ")
        value = err.get("input") if loc else None
    field = ".".join(x for x in (prefix, sub) if x) or None
    return ConfigError(message + more, source=source, field=field, value=value)


_T = TypeVar("_T")


def _plain_scalars(value: Any) -> Any:
    """A NumPy scalar as the Python number or bool it holds (strict pydantic refuses
    ``np.int64`` for an ``int`` and ``np.bool_`` for a ``bool``, which callers pass from
    arrays); anything else unchanged."""
    item = getattr(value, "item", None)
    if item is not None and type(value).__module__ == "numpy" and getattr(value, "ndim", 1) == 0:
        return item()
    return value


def _converting(func: Callable[..., Any]) -> Callable[..., Any]:
    """``func`` (a model's validate classmethod, unbound) raising ConfigError."""
    from pydantic import ValidationError

    @functools.wraps(func)
    def validate(klass: Any, *args: Any, **kwargs: Any) -> Any:
        try:
            return func(klass, *args, **kwargs)
        except ValidationError as exc:
            raise config_error_from_validation(exc, source=klass.__name__) from None

    return validate


def raise_config_errors(cls: _T) -> _T:
    """Make a pydantic model's or pydantic dataclass's constructor (and a model's
    ``model_validate`` / ``model_validate_json``) raise :class:`ConfigError` through
    :func:`config_error_from_validation`, naming the class and the field:
    ``PlannerConfig: field 'epsilon': must be a finite number >= 1 (got 0.5)``. Positional
    arguments are named by their field, so an error never names a bare index. On a base
    class it covers every subclass, each error named by the class constructed."""
    import dataclasses

    from pydantic import ValidationError

    klass: Any = cls
    init = klass.__init__
    names = ([f.name for f in dataclasses.fields(klass) if f.init]
             if dataclasses.is_dataclass(klass) else [])

    @functools.wraps(init)
    def converting_init(self: Any, *args: Any, **kwargs: Any) -> None:
        if args and len(args) <= len(names):
            kwargs = {**dict(zip(names, args, strict=False)), **kwargs}
            args = ()
        elif args and not names:  # a model takes keywords only (Python would say TypeError)
            raise ConfigError(f"takes keyword arguments only, got {len(args)} positional",
                              source=type(self).__name__, value=args[0])
        try:
            init(self, *args, **kwargs)
        except ValidationError as exc:  # named by the class built (a subclass too)
            raise config_error_from_validation(exc, source=type(self).__name__) from None

    klass.__init__ = converting_init
    for method in ("model_validate", "model_validate_json", "model_validate_strings"):
        if hasattr(klass, method):
            setattr(klass, method, classmethod(_converting(getattr(klass, method).__func__)))
    return cls


@overload
def config_dataclass(cls: type[_T], /) -> type[_T]: ...
@overload
def config_dataclass(*, frozen: bool = True) -> Callable[[type[_T]], type[_T]]: ...


@dataclass_transform(frozen_default=True, field_specifiers=(dataclasses_field,))
def config_dataclass(cls: type[_T] | None = None, /, *, frozen: bool = True
                     ) -> type[_T] | Callable[[type[_T]], type[_T]]:
    """travnav's one configuration style: a frozen pydantic dataclass (the dataclass API:
    ``fields``, ``replace``, ``asdict``; validated on construction, ``replace`` included)
    with strict types (no bool for a number, no "1" for a number, no "yes" for a bool; NumPy
    scalars are taken as the Python values they hold), unknown fields refused, and every bad
    value a :class:`ConfigError` ``Class: field 'x': message (got value)``. Checks beyond a
    type are pydantic ``field_validator`` / ``model_validator`` methods raising ValueError
    (:class:`FieldValueError` to name another field)."""

    def wrap(klass: type[_T]) -> type[_T]:
        from pydantic import ConfigDict, field_validator
        from pydantic.dataclasses import dataclass as pydantic_dataclass

        validator = field_validator("*", mode="before")(
            classmethod(lambda _cls, value: _plain_scalars(value)))
        klass._plain_scalars_ = validator  # type: ignore[attr-defined]
        built: Any = pydantic_dataclass(frozen=frozen, config=ConfigDict(
            strict=True, extra="forbid", arbitrary_types_allowed=True))(klass)
        return raise_config_errors(cast("type[_T]", built))

    return wrap if cls is None else wrap(cls)
