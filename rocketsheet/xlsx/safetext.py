"""Neutralising student-controlled text for a CSV, a terminal or an HTML page: one place.

Everything a student controls (the programmer name, labels, sheet and file names, formula text
quoted in a message) is hostile by the time it reaches one of these:

* a **CSV** that a spreadsheet opens: a field starting with ``=``, ``+``, ``-`` or ``@`` is read
  as a formula (``=HYPERLINK(...)``), and tab or carriage return first hide the same thing
  from a trimming reader (OWASP's CSV-injection rule). :func:`csv_field` turns every control
  character into a space, trims, caps the length, and puts a single quote before a field
  whose first character is one of those (a plain decimal number such as ``-3.5`` is a number,
  not a formula, and is left as it is);
* a **terminal**: ANSI escape sequences clear the screen or recolour it, and a newline starts a
  fake ``PASS`` line. :func:`terminal` removes escape sequences and replaces every control
  character (newlines included) and every bidirectional override with a space;
  :func:`terminal_block` does the same to text of several lines that we laid out ourselves,
  keeping only its newlines, and caps each line;
* an **HTML** page: :func:`html` escapes ``& < > " '``.

Each function takes any value (``None`` is the empty string) and returns ``str``.
"""

from __future__ import annotations

import html as _html
import re

#: Longest student string kept in a CSV field, characters (a path may be 4096 bytes).
MAX_CSV_CHARS = 4096
#: Longest student string printed on one line of a terminal, characters.
MAX_TERMINAL_CHARS = 300
#: csv.field_size_limit() that reads back every field csv_field() can write.
CSV_FIELD_SIZE_LIMIT = MAX_CSV_CHARS + 16

ELLIPSIS = "…"
#: What a spreadsheet reads as the start of a formula (OWASP CSV injection).
FORMULA_START = ("=", "+", "-", "@", "\t", "\r")

#: ANSI/VT escape sequences: CSI (ESC [ or the 8-bit CSI), OSC/DCS/PM/APC strings up to their
#: terminator (BEL or ESC \\), and two-character escapes.
_ANSI = re.compile(
    r"(?:\x1b\[|\x9b)[0-?]*[ -/]*[@-~]?"
    r"|(?:\x1b[\]PX^_]|[\x90\x9d\x9e\x9f\x98])[^\x07\x1b\x9c]*(?:\x07|\x1b\\|\x9c)?"
    r"|\x1b[ -/]*[0-~]?")
#: C0 and C1 control characters, DEL, line and paragraph separators, and the bidirectional
#: formatting characters (which can make a terminal show text in an order it is not in).
_CONTROL = re.compile(r"[\x00-\x1f\x7f-\x9f\u2028\u2029\u200e\u200f\u202a-\u202e"
                      r"\u2066-\u2069\u061c]")
_CONTROL_BUT_NEWLINE = re.compile(r"[\x00-\x09\x0b-\x1f\x7f-\x9f\u2028\u2029\u200e\u200f"
                                  r"\u202a-\u202e\u2066-\u2069\u061c]")
_NUMBER = re.compile(r"-?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def _text(value) -> str:
    return "" if value is None else value if isinstance(value, str) else str(value)


def cap(text: str, limit: int) -> str:
    """``text`` cut to at most ``limit`` characters, an ellipsis marking a cut."""
    return text if len(text) <= limit else text[:max(limit - 1, 0)] + ELLIPSIS


def csv_field(value, limit: int = MAX_CSV_CHARS, keep_numbers: bool = True) -> str:
    """One CSV field a spreadsheet will show as text, never run as a formula. A plain
    number such as ``-3.5`` stays a number unless ``keep_numbers`` is False (a text
    column, a name or a note, where even ``-1`` is quoted)."""
    s = _ANSI.sub("", _text(value))
    s = _CONTROL.sub(" ", s).strip()
    s = cap(s, limit)
    if s.startswith(FORMULA_START) and not (keep_numbers and _NUMBER.fullmatch(s)):
        s = "'" + s
    return s


def csv_row(row: dict, limit: int = MAX_CSV_CHARS) -> dict:
    """Every field of a CSV row through :func:`csv_field`."""
    return {k: csv_field(v, limit) for k, v in row.items()}


def terminal(value, limit: int = MAX_TERMINAL_CHARS) -> str:
    """One line of text that prints as itself: no escape sequences, no control characters
    (a newline or tab becomes a space), at most ``limit`` characters."""
    s = _ANSI.sub("", _text(value))
    return cap(_CONTROL.sub(" ", s), limit)


def terminal_block(value, line_limit: int = 2000) -> str:
    """Text of several lines laid out by us: each line as :func:`terminal` makes it (up to
    ``line_limit`` characters), the newlines kept."""
    s = _ANSI.sub("", _text(value)).replace("\r\n", "\n")
    return "\n".join(cap(line, line_limit) for line in
                     _CONTROL_BUT_NEWLINE.sub(" ", s).split("\n"))


def html(value, limit: int | None = None) -> str:
    """Text for an HTML page or attribute: escaped, control characters removed, capped."""
    s = _CONTROL_BUT_NEWLINE.sub(" ", _ANSI.sub("", _text(value)))
    if limit is not None:
        s = cap(s, limit)
    return _html.escape(s, quote=True)


__all__ = ["csv_field", "csv_row", "terminal", "terminal_block", "html", "cap",
           "MAX_CSV_CHARS", "MAX_TERMINAL_CHARS", "CSV_FIELD_SIZE_LIMIT", "FORMULA_START"]
