"""A1 cell addresses: column letters and numbers, without importing openpyxl."""

from __future__ import annotations

import functools
import re

_A1 = re.compile(r"^\$?([A-Za-z]{1,3})\$?(\d+)$")


@functools.lru_cache(maxsize=None)
def col_index(letters: str) -> int:
    """'A' -> 1, 'XFD' -> 16384."""
    n = 0
    for ch in letters.upper():
        n = n * 26 + ord(ch) - 64
    return n


@functools.lru_cache(maxsize=None)
def col_letter(n: int) -> str:
    """1 -> 'A', 16384 -> 'XFD'."""
    out = ""
    while n:
        n, rem = divmod(n - 1, 26)
        out = chr(65 + rem) + out
    return out


def cell_ref(row: int, col: int) -> str:
    """(6, 2) -> 'B6'."""
    return f"{col_letter(col)}{row}"


def cell_name(sheet: str, row: int, col: int) -> str:
    """('Numerical', 6, 2) -> 'Numerical!B6', as the reports name a cell."""
    return f"{sheet}!{cell_ref(row, col)}"


def parse_ref(ref: str) -> tuple[int, int]:
    """'B6' or '$B$6' -> (6, 2)."""
    m = _A1.match(ref.strip())
    if not m:
        raise ValueError(f"not a cell address: {ref!r}")
    return int(m.group(2)), col_index(m.group(1))
