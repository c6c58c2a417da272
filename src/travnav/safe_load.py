"""Bounded readers for the text files users give travnav (map YAML, scenarios, camera_info,
JSON): every bad file is a :class:`~travnav.errors.ConfigError` naming the file, never a
traceback, a hang or an allocation the file's size does not justify.

- :func:`read_text` checks the size before reading and decodes strict UTF-8 (an error names
  the byte offset and the line).
- :func:`load_yaml` is PyYAML's safe loader with four changes: YAML 1.2 floats without a dot
  (``5e-2``, ``1E3``) are floats, as yaml-cpp (nav2's map_server) reads them, not strings as
  YAML 1.1 says; a duplicate mapping key is an error (PyYAML silently keeps the last);
  nesting deeper than ``max_depth`` is an error before PyYAML's recursive composer overflows
  the stack; aliases are budgeted by the size of the document they expand to (a "billion
  laughs" file is refused in linear time; a recursive alias is refused).
- :func:`load_json` bounds the nesting depth before :func:`json.loads` recurses.

Hand-written on top of PyYAML (kept as the parser) because no maintained library offers
these limits for PyYAML's safe loader; ``ruamel.yaml`` rejects duplicates but has no alias
budget.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

from travnav.errors import ConfigError

#: Largest text file read (bytes): scenario, map and camera_info files are a few kB.
MAX_TEXT_BYTES = 1024 * 1024
#: Deepest nesting of sequences/mappings accepted (scenarios need 4).
MAX_DEPTH = 64
#: Most aliases (``*name``) a document may hold.
MAX_ALIASES = 256
#: Most nodes the document may hold, and expand to counting every alias as a copy of its
#: anchor (a scenario has ~200).
MAX_EXPANDED_NODES = 20_000

# YAML 1.2 core schema float (a superset of YAML 1.1's for what matters here: "5e-2").
_FLOAT_12 = re.compile(r"""^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?
                         |[-+]?\.(?:inf|Inf|INF)|\.(?:nan|NaN|NAN))$""", re.X)


def read_text(path: str | Path, what: str, *, max_bytes: int = MAX_TEXT_BYTES) -> str:
    """The UTF-8 text of ``path`` (a leading BOM dropped); ConfigError when it cannot be read,
    is not a regular file, is larger than ``max_bytes`` or is not valid UTF-8."""
    p = Path(path)
    source = str(path)
    try:
        if p.is_dir():
            raise ConfigError(f"cannot read {what}: is a directory", source=source)
        if p.exists() and not p.is_file():  # a FIFO would block, a device never end
            raise ConfigError(f"cannot read {what}: not a regular file", source=source)
        with p.open("rb") as fh:
            data = fh.read(max_bytes + 1)
    except ConfigError:
        raise  # ours, above (it is a ValueError too: not the NUL case below)
    except OSError as exc:
        raise ConfigError(f"cannot read {what}: {exc.strerror or exc}", source=source) from None
    except ValueError as exc:  # an embedded NUL in the path
        raise ConfigError(f"cannot read {what}: {exc}", source=source) from None
    if len(data) > max_bytes:
        raise ConfigError(f"{what} is larger than {max_bytes:,} bytes", source=source)
    return decode_utf8(data, source, what)


def decode_utf8(data: bytes, source: str, what: str = "file") -> str:
    """Strict UTF-8 decoding; the error names the offset, the line and the bad byte."""
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        raise ConfigError(f"{what} is not UTF-8 text: byte 0x{data[exc.start]:02x} at offset "
                          f"{exc.start} (line {line})", source=source) from None
    return text.removeprefix("\ufeff")


class _BoundedLoader(yaml.SafeLoader):
    """SafeLoader with YAML 1.2 floats, duplicate-key errors and depth/alias budgets."""

    max_depth = MAX_DEPTH

    def __init__(self, stream: str) -> None:
        super().__init__(stream)
        self._depth = 0
        self._aliases = 0
        self._nodes = 0

    def compose_node(self, parent: Node | None, index: Any) -> Node:
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > MAX_ALIASES:
                raise _marked(f"more than {MAX_ALIASES} aliases", self.peek_event().start_mark)
            return super().compose_node(parent, index)
        self._nodes += 1
        if self._nodes > MAX_EXPANDED_NODES:
            raise _marked(f"more than {MAX_EXPANDED_NODES:,} nodes", self.peek_event().start_mark)
        self._depth += 1
        try:
            if self._depth > self.max_depth:
                raise _marked(f"nested deeper than {self.max_depth} levels",
                              self.peek_event().start_mark)
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1

    def construct_mapping(self, node: MappingNode, deep: bool = False) -> dict:
        seen: dict[Any, Any] = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue
            key = self.construct_object(key_node, deep=True)
            try:
                if key in seen:
                    raise yaml.constructor.ConstructorError(
                        "while constructing a mapping", node.start_mark,
                        f"duplicate key {key!r} (first at line {seen[key].line + 1})",
                        key_node.start_mark)
                seen[key] = key_node.start_mark
            except TypeError:
                pass  # an unhashable key: PyYAML's own check below reports it
        return super().construct_mapping(node, deep=deep)


_BoundedLoader.add_implicit_resolver("tag:yaml.org,2002:float", _FLOAT_12,
                                     list("-+0123456789."))


def _expanded_size(root: Node) -> int:
    """Nodes the document expands to when every alias is copied; raises on a cycle or when the
    budget is exceeded. Iterative and memoised, so linear in the composed graph."""
    sizes: dict[int, int] = {}
    on_stack: set[int] = set()
    stack: list[tuple[Node, bool]] = [(root, False)]
    while stack:
        node, done = stack.pop()
        key = id(node)
        if done:
            on_stack.discard(key)
            if isinstance(node, SequenceNode):
                children: list[Node] = list(node.value)
            elif isinstance(node, MappingNode):
                children = [n for pair in node.value for n in pair]
            else:
                children = []
            total = 1 + sum(sizes[id(c)] for c in children)
            if total > MAX_EXPANDED_NODES:
                raise _marked(f"aliases expand the document beyond {MAX_EXPANDED_NODES:,} "
                              "nodes", node.start_mark)
            sizes[key] = total
            continue
        if key in sizes:
            continue
        if key in on_stack:
            raise _marked("recursive alias", node.start_mark)
        if isinstance(node, ScalarNode):
            sizes[key] = 1
            continue
        on_stack.add(key)
        stack.append((node, True))
        kids = (node.value if isinstance(node, SequenceNode)
                else [n for pair in node.value for n in pair])
        for child in kids:
            if id(child) in on_stack:
                raise _marked("recursive alias", child.start_mark)
            if id(child) not in sizes:
                stack.append((child, False))
    return sizes[id(root)]


def load_yaml(text: str, source: str, *, max_depth: int = MAX_DEPTH) -> Any:
    """Parse one YAML document with the limits above; ConfigError(source) on any problem."""
    loader: _BoundedLoader | None = None
    try:
        loader = _BoundedLoader(text)
        loader.max_depth = max_depth
        node = loader.get_single_node()
        if node is None:
            return None
        _expanded_size(node)
        return loader.construct_document(node)
    except yaml.YAMLError as exc:
        raise ConfigError(f"not valid YAML{_one_line(exc)}", source=source) from None
    except (ValueError, TypeError, OverflowError, RecursionError) as exc:
        # PyYAML's constructors raise these for e.g. a timestamp like 2001-13-45
        raise ConfigError(f"not valid YAML: {type(exc).__name__}: {exc}", source=source) from None
    finally:
        if loader is not None:
            loader.dispose()


def load_yaml_file(path: str | Path, what: str, *, max_bytes: int = MAX_TEXT_BYTES,
                   max_depth: int = MAX_DEPTH) -> Any:
    """:func:`read_text` then :func:`load_yaml`."""
    return load_yaml(read_text(path, what, max_bytes=max_bytes), str(path), max_depth=max_depth)


def _marked(problem: str, mark: Any) -> yaml.MarkedYAMLError:
    return yaml.MarkedYAMLError(problem=problem, problem_mark=mark)


def _one_line(exc: Exception) -> str:
    """" at line 3, column 1: duplicate key 'a'" rather than PyYAML's multi-line snippet."""
    if isinstance(exc, yaml.MarkedYAMLError) and exc.problem:
        mark = exc.problem_mark
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        return f"{where}: " + " ".join(exc.problem.split())
    return ": " + " ".join(str(exc).split())


def json_depth_ok(text: str, max_depth: int) -> bool:
    """True when the brackets of ``text`` (outside strings) nest at most ``max_depth`` deep."""
    depth = 0
    in_str = False
    escape = False
    for ch in text:
        if in_str:
            if escape:
                escape = False
            elif ch == "\\":
                escape = True
            elif ch == '"':
                in_str = False
        elif ch == '"':
            in_str = True
        elif ch in "[{":
            depth += 1
            if depth > max_depth:
                return False
        elif ch in "]}":
            depth -= 1
    return True


def load_json(text: str, source: str, *, max_depth: int = MAX_DEPTH) -> Any:
    """:func:`json.loads` with a nesting bound checked first (no RecursionError) and NaN/Infinity
    refused (JSON has none); ConfigError(source) on any problem."""
    if not json_depth_ok(text, max_depth):
        raise ConfigError(f"not valid JSON: nested deeper than {max_depth} levels", source=source)

    def no_constant(name: str) -> None:
        raise ValueError(f"{name} is not JSON")

    try:
        return json.loads(text, parse_constant=no_constant)
    except (ValueError, RecursionError) as exc:
        raise ConfigError(f"not valid JSON: {exc}", source=source) from None


__all__ = ["MAX_ALIASES", "MAX_DEPTH", "MAX_EXPANDED_NODES", "MAX_TEXT_BYTES", "decode_utf8",
           "json_depth_ok", "load_json", "load_yaml", "load_yaml_file", "read_text"]
