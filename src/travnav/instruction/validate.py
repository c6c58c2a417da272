"""The one check every instruction passes before a parser sees it.

A control or invisible format character inside a word ("cur\\x00tain", "cur\\u200btain") makes
the tokenizer split it into two landmarks ("cur", "tain") that no detector will ever match, so
the curtain is never excluded from the traversable set: refused, with its position. Line breaks
and tabs are whitespace to a reader and become spaces (same length, so spans stay valid).
Surrogates are what Python makes of non-UTF-8 bytes in argv (``surrogateescape``) or of a lone
``\\ud800`` escape in JSON; they cannot be written as UTF-8, so they are refused here rather
than turning into invalid JSON output or ``\\udcff`` in report.json.

Hand-written over :mod:`unicodedata` categories: the rule is three lines and no library
offers exactly "refuse Cc/Cf/Cs except whitespace".
"""

from __future__ import annotations

import unicodedata

from travnav.errors import InputError

#: Characters a reader sees as a space: tab, line feed, vertical tab, form feed, carriage
#: return, NEL, line and paragraph separators.
_SPACES = frozenset("\t\n\x0b\x0c\r\x85\u2028\u2029")
#: Longest instruction accepted (characters): a spoken or typed instruction is a sentence or
#: a few; the rules backend's work grows with the text.
MAX_INSTRUCTION_CHARS = 10_000


def check_text(text: object, what: str = "instruction") -> str:
    """``text`` with whitespace controls turned into spaces; InputError (naming ``what`` and the
    character position) for a non-str, an over-long text, a surrogate (non-UTF-8 input) or any
    other control / invisible format character."""
    if not isinstance(text, str):
        raise InputError(f"{what}: must be a string, got {type(text).__name__}")
    if len(text) > MAX_INSTRUCTION_CHARS:
        raise InputError(f"{what}: longer than {MAX_INSTRUCTION_CHARS:,} characters "
                         f"({len(text):,})")
    out = None
    for pos, ch in enumerate(text):
        if ch.isprintable() or ch == " ":
            continue
        if ch in _SPACES:
            if out is None:
                out = list(text)
            out[pos] = " "
            continue
        cat = unicodedata.category(ch)
        if cat == "Cs":
            code = ord(ch)
            if 0xDC80 <= code <= 0xDCFF:  # surrogateescape of a non-UTF-8 byte
                raise InputError(f"{what}: not UTF-8 text: byte 0x{code - 0xDC00:02x} at "
                                 f"position {pos}")
            raise InputError(f"{what}: lone surrogate U+{code:04X} at position {pos} "
                             "(not valid Unicode text)")
        if cat in ("Cc", "Cf"):
            name = unicodedata.name(ch, "control character")
            raise InputError(f"{what}: {name.lower()} U+{ord(ch):04X} at position {pos} "
                             f'near "{_context(text, pos)}"')
    return text if out is None else "".join(out)


def _context(text: str, pos: int) -> str:
    """A few printable characters either side of ``pos``, the bad one shown escaped."""
    left = text[max(0, pos - 12):pos]
    right = text[pos + 1:pos + 13]
    return f"{left}\\u{ord(text[pos]):04x}{right}".encode("ascii", "backslashreplace").decode()


__all__ = ["MAX_INSTRUCTION_CHARS", "check_text"]
