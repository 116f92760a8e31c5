"""Defined names, resolved as Excel resolves them: a name defined for the formula's own sheet
(``localSheetId``) first, then the workbook's name. A name stands for a reference, a constant
or a formula; one pointing into another file is an external target (reported, never
followed)."""

from __future__ import annotations

import functools

from ..errors import FormulaError
from .parse import parse


class Names:
    def __init__(self, wb):
        self.book_names = dict(getattr(wb, "names", {}) or {})
        self.local = {(s.upper(), n.upper()): t
                      for (s, n), t in (getattr(wb, "local_names", {}) or {}).items()}

    def text(self, name: str, sheet: str | None):
        if sheet is not None:
            t = self.local.get((sheet.upper(), name))
            if t is not None:
                return t
        return self.book_names.get(name)

    def tree(self, name: str, sheet: str | None):
        """The tree a name stands for (all references absolute), or None when undefined."""
        text = self.text(name, sheet)
        if text is None:
            return None
        return _tree(text)

    def externals(self):
        """(scope, name, text) of every name that points into another file."""
        out = []
        for name, text in self.book_names.items():
            if _external(text):
                out.append((None, name, text))
        for (sheet, name), text in self.local.items():
            if _external(text):
                out.append((sheet, name, text))
        return out

    def resolve_reference(self, name, sheet):
        """For INDIRECT: ("ref", sheet, r1, c1, r2, c2), ("external", text) or None."""
        tree = self.tree(name, sheet)
        if tree is None:
            return None
        if tree[0] == "external":
            return tree
        if tree[0] == "ref":
            _, sh, r1, c1, r2, c2, _ = tree
            return ("ref", sh, min(r1, r2), min(c1, c2), max(r1, r2), max(c1, c2))
        return None


def _external(text: str) -> bool:
    import re
    return "[" in re.sub(r'"(?:[^"]|"")*"', "", text)


@functools.lru_cache(maxsize=1024)
def _tree(text: str):
    try:
        tree = parse("=" + text.lstrip("="))
    except FormulaError:
        return ("err", "#NAME?")
    return _absolute(tree)


def _absolute(n):
    """A name's references do not move with the cell that uses it."""
    k = n[0]
    if k == "ref":
        return n[:6] + ((True, True, True, True),)
    if k == "op":
        return ("op", n[1], _absolute(n[2]), _absolute(n[3]))
    if k == "chain":
        return ("chain", n[1], tuple(_absolute(x) for x in n[2]))
    if k == "un":
        return ("un", n[1], _absolute(n[2]))
    if k == "fn":
        return ("fn", n[1], tuple(_absolute(x) for x in n[2]))
    return n
