"""Finding what to check in a workbook, whatever its layout.

1. The defined names of our template (``TotalImpulse``, ``Apogee_Numerical``, ...).
2. Labels: the paper's labels and reasonable variants, compared after normalisation (case,
   spacing, punctuation and units in brackets do not matter).
3. The time-step table, by its header row, wherever it sits and whatever its column order.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field

from . import layout
from .refs import cell_ref as _cell_ref
from .workbook import SheetData, WorkbookData, resolve_name

_FEET = re.compile(r"\b(ft|feet|foot)\b")
_FEET_WORD = re.compile(r"\b(in )?(feet|foot)\b")
_UNITS = {"ft": "ft", "feet": "ft", "foot": "ft", "m": "m", "meters": "m", "metres": "m",
          "meter": "m", "mph": "mph", "g": "G"}


def normalise(text: str) -> tuple[str, str]:
    """(words, unit) of a label: 'Apogee (Feet)' -> ('apogee', 'ft')."""
    t = str(text).strip().lower()
    unit = ""
    for bracket in re.findall(r"[\(\[]([^\)\]]*)[\)\]]", t):
        b = bracket.strip()
        if _FEET.search(b):
            unit = "ft"
        elif b in _UNITS:
            unit = _UNITS[b]
    t = re.sub(r"[\(\[][^\)\]]*[\)\]]", " ", t)
    if _FEET_WORD.search(t) and not unit:   # "Apogee Feet"; a bare "Ft" is Figure 31's thrust
        unit = "ft"
        t = _FEET_WORD.sub(" ", t)
    t = re.sub(r"[^a-z0-9+]+", " ", t).strip()
    t = re.sub(r"\s+", " ", t)
    return t, unit


def _words(text: str) -> str:
    return normalise(text)[0]


def cell_ref(row: int, col: int) -> str:
    return _cell_ref(row, col)


@dataclass
class Found:
    """A located cell."""

    sheet: str
    row: int
    col: int
    how: str                #: "name", "label" or "table"

    @property
    def ref(self) -> str:
        return cell_ref(self.row, self.col)

    @property
    def where(self) -> str:
        return f"{self.sheet}!{self.ref}"


@dataclass
class FoundTable:
    sheet: str
    header_row: int
    columns: dict           #: column key -> column number
    rows: list              #: data row numbers
    missing: list = field(default_factory=list)


# ------------------------------------------------------------------------------------------


def _label_index(sheet: SheetData) -> dict[str, list[tuple[int, int]]]:
    idx: dict[str, list] = {}
    for (r, c), v in sheet.constants.items():
        if isinstance(v, str) and v.strip():
            idx.setdefault(_words(v), []).append((r, c))
            # "Label: value" or "Apogee:" forms
            if ":" in v:
                idx.setdefault(_words(v.split(":")[0]), []).append((r, c))
    for lst in idx.values():
        lst.sort()
    return idx


class Locator:
    """Finds the sheets, cells and tables of each method in one workbook."""

    def __init__(self, wb: WorkbookData):
        self.wb = wb
        self._labels = {t: _label_index(s) for t, s in wb.sheets.items()}

    # -- sheets -----------------------------------------------------------------------------

    def sheet_for(self, sheet_layout: layout.SheetLayout | None, title: str,
                  keywords: tuple[str, ...] = ()) -> str | None:
        """The sheet holding a method: by defined names, by title, then by its labels."""
        if sheet_layout is not None:
            for c in sheet_layout.cells:
                if c.name and (t := resolve_name(self.wb, c.name)):
                    if self.wb.sheet(t[0]):
                        return self.wb.sheet(t[0]).title
        want = _words(title)
        for t in self.wb.sheets:
            if _words(t) == want or any(_words(t) == _words(k) for k in keywords):
                return t
        for t in self.wb.sheets:
            w = _words(t)
            if want in w or any(_words(k) in w for k in keywords):
                return t
        return None

    # -- cells ------------------------------------------------------------------------------

    def by_name(self, name: str | None) -> Found | None:
        if not name:
            return None
        t = resolve_name(self.wb, name)
        if t is None or self.wb.sheet(t[0]) is None:
            return None
        return Found(self.wb.sheet(t[0]).title, t[1], t[2], "name")

    def by_label(self, sheet: str, labels: tuple[str, ...], unit: str | None = None,
                 exclude_unit: str | None = None) -> Found | None:
        """The value cell right of the first label matching one of ``labels``."""
        idx = self._labels.get(sheet, {})
        sd = self.wb.sheets[sheet]
        for label in labels:
            for (r, c) in idx.get(_words(label), []):
                text = sd.constants.get((r, c))
                u = normalise(text)[1]
                if unit and u != unit:
                    continue
                if exclude_unit and u == exclude_unit:
                    continue
                for cc in range(c + 1, c + 7):
                    if (r, cc) in sd.formulas:
                        return Found(sheet, r, cc, "label")
                    v = sd.constants.get((r, cc))
                    if isinstance(v, (int, float)) and not isinstance(v, bool):
                        return Found(sheet, r, cc, "label")
                    if isinstance(v, str) and not re.match(r"^\s*eq\s*\d+\s*$", v, re.I) \
                            and _words(v) not in ("", "amount"):
                        # a text input (a name) or a unit: text inputs are accepted only if
                        # the label is for a text input
                        continue
        return None

    def cell(self, sheet: str | None, c: layout.Cell) -> Found | None:
        found = self.by_name(c.name)
        if found and (sheet is None or found.sheet == sheet):
            return found
        if sheet is None:
            return None
        return self.by_label(sheet, (c.label,) + c.aliases)

    # -- tables -----------------------------------------------------------------------------

    def table(self, sheet: str, table: layout.Table, required=("time", "speed", "height")) \
            -> FoundTable | None:
        """The time-step table: the row whose cells match most column headers."""
        sd = self.wb.sheets[sheet]
        rows: dict[int, list] = {}
        for (r, c), v in sd.constants.items():
            if isinstance(v, str):
                rows.setdefault(r, []).append((c, v))
        best = None
        for r, cells in rows.items():
            cols = self._match_columns(table, cells)
            if not all(k in cols for k in required if k in [c.key for c in table.columns]):
                continue
            if best is None or len(cols) > len(best[1]):
                best = (r, cols)
        if best is None:
            return None
        header, cols = best
        tcol = cols["time"]
        data = []
        r = header + 1
        while (r, tcol) in sd.formulas or isinstance(sd.constants.get((r, tcol)), (int, float)):
            data.append(r)
            r += 1
        missing = [c.key for c in table.columns if c.key not in cols and not c.optional]
        return FoundTable(sheet, header, cols, data, missing)

    @staticmethod
    def _match_columns(table: layout.Table, cells) -> dict:
        cols: dict[str, int] = {}
        for c, text in sorted(cells):
            words, unit = normalise(text)
            for col in table.columns:
                if col.key in cols:
                    continue
                names = {_words(col.header)} | {_words(a) for a in col.aliases}
                if words not in names:
                    continue
                if col.key == "feet" and unit != "ft":
                    continue
                if col.key != "feet" and unit == "ft":
                    continue
                cols[col.key] = c
                break
        return cols
