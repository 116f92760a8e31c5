"""The one reader of the text files a user gives: thrust curves (``.eng``), config files and
weights or rubric files (TOML), rosters (CSV).

Each kind of file is read by the same rules, with its own size cap and error class: the path
must be a file of at most that size, holding no NUL byte, in UTF-8 with or without a byte-order
mark (a thrust curve may also be Latin-1, as older vendor files are). Every refusal is one line
naming the file. The text goes to the parser of its kind, in the layer that owns it
(model.motors.parse_eng, model.presets, grading.roster, grading.rubric), which reads no file.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from ..errors import MotorFileError, PresetError, RosterError, RubricError
from ..model.motors import Motor, parse_eng, preset_motor


@dataclass(frozen=True)
class Kind:
    noun: str                    #: what the file is called in a message
    max_bytes: int               #: larger files are refused unread
    error: type                  #: the RocketsheetError a refusal raises
    fallback: str | None = None  #: the encoding tried when the bytes are not UTF-8
    hint: str = ""               #: said after "is not UTF-8 text"
    toml: bool = False           #: a TOML file: its nesting is bounded before it is parsed


KINDS = {
    "motor": Kind("thrust-curve file", 1_000_000, MotorFileError, fallback="latin-1"),
    "config": Kind("config", 1_000_000, PresetError, toml=True),
    "weights": Kind("weights", 1_000_000, RubricError, toml=True),
    "roster": Kind("roster", 5 * 2**20, RosterError, hint=" (save it as CSV UTF-8)"),
}


def read_text(path: str | Path, kind: str) -> str:
    """The text of a user's file of one of the :data:`KINDS`, or its error with one line."""
    k = KINDS[kind]
    p = Path(path)
    try:
        if p.is_dir():
            raise k.error(f"{path} is a folder, not a {k.noun}")
        size = p.stat().st_size
        if size > k.max_bytes:
            raise k.error(f"{k.noun} {path} is too large ({size:,} bytes; at most "
                          f"{k.max_bytes:,})")
        data = p.read_bytes()
    except OSError as e:
        raise k.error(f"cannot read {k.noun} {path}: {e.strerror}") from None
    if b"\0" in data:
        raise k.error(f"{path} is not a text file")
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError:
        if k.fallback:
            return data.decode(k.fallback)
        raise k.error(f"{k.noun} {path} is not UTF-8 text{k.hint}") from None
    if k.toml and toml_depth(text) > MAX_TOML_NESTING:
        raise k.error(f"{k.noun} {path} is nested more than {MAX_TOML_NESTING} levels deep "
                      "(arrays, inline tables or dotted table names)")
    return text


#: How deep the arrays, inline tables and table names of a TOML file may nest (Python's
#: TOML parser recurses once a level: 5 000 levels were a RecursionError).
MAX_TOML_NESTING = 32


def toml_depth(text: str) -> int:
    """The deepest nesting of arrays and inline tables in TOML text, or of the dots of a
    table header, strings and comments skipped (a scan, no parse)."""
    depth = deepest = 0
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch in "\"'":
            quote = text[i:i + 3] if text[i:i + 3] in ('"""', "'''") else ch
            j = i + len(quote)
            while j < n and not text.startswith(quote, j):
                j += 2 if quote[0] == '"' and text[j] == "\\" else 1
            i = j + len(quote)
            continue
        if ch == "#":
            j = text.find("\n", i)
            i = n if j < 0 else j
            continue
        if ch in "[{":
            depth += 1
            if ch == "[" and depth == 1:        # a table header: its dotted name's depth
                end = text.find("]", i)
                line = text[i:end if end >= 0 else n]
                deepest = max(deepest, line.count(".") + 1)
            deepest = max(deepest, depth)
        elif ch in "]}":
            depth = max(0, depth - 1)
        i += 1
    return deepest


def load_motor(spec: str | Path) -> Motor:
    """A motor from a thrust-curve file's path, or else a shipped preset named without
    ``.eng`` (any case)."""
    p = Path(spec)
    if p.exists():
        return parse_eng(read_text(p, "motor"), str(p))
    return preset_motor(spec)


def load_scenario(preset: str | None, config: str | Path | None, overrides: dict):
    """The scenario of a preset or a config file's path (PresetError for both), then the
    ``overrides`` given (an input whose value is None was not given)."""
    from ..model.presets import resolve_scenario
    text = read_text(config, "config") if config else None
    return resolve_scenario(preset, text, {k: v for k, v in overrides.items() if v is not None},
                            config_name=str(config))
