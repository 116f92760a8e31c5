"""Finding labelled cells in a student's own layout.

Labels are compared after normalisation (case, accents, spacing, punctuation, Greek letters
and units in brackets do not matter: "Air density ρ (kg/m³)" reads as ``air density rho``
with unit ``kg/m3``). The value of a label is the first number or formula to its right, or
else below it; the search never runs past a blank cell, into another label, or into a table
header. Unit cells ("kg", "(g)", "m/s") beside a value are read as its unit.

The formulas are the main evidence for the time-step tables (:mod:`.table`); the labels
found here confirm them and find the cells no formula structure identifies.
"""

from __future__ import annotations

import functools
import re
import unicodedata
from dataclasses import dataclass

from ..engine.address import cell_ref
from ..xlsx.reader import WorkbookData, resolve_name
from ..xlsx.sheet import SheetData

_GREEK = {"ρ": "rho", "Δ": "delta ", "δ": "delta ", "μ": "mu", "π": "pi", "θ": "theta",
          "²": "2", "³": "3", "·": " ", "×": "x", "−": "-", "–": "-", "—": "-", "₀": "0",
          "ₒ": "o", "°": " deg "}
#: unit words -> canonical unit
_UNIT_WORDS = {
    "ft": "ft", "feet": "ft", "foot": "ft", "m": "m", "meters": "m", "metres": "m",
    "meter": "m", "metre": "m", "metros": "m", "mph": "mph", "g": "g", "grams": "g",
    "gram": "g", "gr": "g", "gramos": "g", "kg": "kg", "kilograms": "kg", "cm": "cm",
    "mm": "mm", "in": "in", "inches": "in", "inch": "in", "s": "s", "sec": "s", "seconds": "s",
    "secs": "s", "seg": "s", "ms": "ms", "msec": "ms", "milliseconds": "ms", "m/s": "m/s",
    "m/sec": "m/s", "mps": "m/s", "ft/s": "ft/s", "fps": "ft/s", "n": "N", "newtons": "N",
    "newton": "N", "n-s": "N-s", "n s": "N-s", "ns": "N-s", "n-sec": "N-s", "n*s": "N-s",
    "n.s": "N-s", "kg/m3": "kg/m3", "kg/m^3": "kg/m3", "m2": "m2", "m^2": "m2",
    "m/s2": "m/s2", "m/s^2": "m/s2", "m/sec^2": "m/s2", "m/sec2": "m/s2", "lb": "lb",
    "lbs": "lb", "oz": "oz", "km/h": "km/h", "kph": "km/h", "no unit": "", "-": "",
}
_BRACKET = re.compile(r"[\(\[]([^\)\]]*)[\)\]]")
_EQ = re.compile(r"^\s*eq(uation)?\.?\s*\d+\s*$", re.I)


def _plain(text: str) -> str:
    t = "".join(_GREEK.get(ch, ch) for ch in str(text))
    t = unicodedata.normalize("NFKD", t)
    return "".join(ch for ch in t if not unicodedata.combining(ch))


@functools.lru_cache(maxsize=65536)
def unit_of(text: str) -> str:
    """The canonical unit a text names ("(kg)", "N-sec", "m/s^2"), or ''."""
    t = _plain(text).strip().lower()
    t = t.strip("()[] ")
    t = re.sub(r"\s+", " ", t)
    return _UNIT_WORDS.get(t, _UNIT_WORDS.get(t.replace(" ", ""), ""))


@functools.lru_cache(maxsize=65536)
def is_unit_text(text: str) -> bool:
    t = _plain(text).strip().lower().strip("()[] ")
    t = re.sub(r"\s+", " ", t)
    return (t in _UNIT_WORDS or t.replace(" ", "") in _UNIT_WORDS or t in ("units", "unit",
            "metric", "amount", "value", "valor", "no unit", "dimensionless", "none"))


@functools.lru_cache(maxsize=65536)
def normalise(text: str) -> tuple[str, str]:
    """(words, unit) of a label: 'Apogee (Feet)' -> ('apogee', 'ft')."""
    t = _plain(text).strip().lower()
    unit = ""
    for bracket in _BRACKET.findall(t):
        u = unit_of(bracket)
        if u or bracket.strip() in ("no unit", "-"):
            unit = unit or u
    t = _BRACKET.sub(" ", t)
    # "Apogee in feet", "Height ft": a trailing unit word
    m = re.search(r"(?:\bin\s+)?\b(feet|foot|ft|meters|metres|mph|ms|grams|cm|mm)\s*$", t)
    if m and not unit and len(t.split()) > 1:
        unit = unit_of(m.group(1))
        t = t[:m.start()]
    t = re.sub(r"[^a-z0-9+]+", " ", t).strip()
    t = re.sub(r"\s+", " ", t)
    return t, unit


def words(text: str) -> str:
    return normalise(text)[0]


@dataclass
class Found:
    """A located cell."""

    sheet: str
    row: int
    col: int
    how: str                #: "name", "label", "role", "value" or "table"
    label: str = ""         #: the label text it was found by
    unit: str = ""          #: unit read from the label or the unit cell

    @property
    def ref(self) -> str:
        return cell_ref(self.row, self.col)

    @property
    def where(self) -> str:
        return f"{self.sheet}!{self.ref}"


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


class Labels:
    """The text cells of every sheet, normalised, and the values beside them."""

    def __init__(self, wb: WorkbookData, headers: dict | None = None):
        self.wb = wb
        #: cells that are table headers, per sheet: a value search stops there
        self.headers = headers or {}
        self.index: dict[str, list] = {}
        for t, sd in wb.sheets.items():
            items = []
            for (r, c), v in sd.constants.items():
                if isinstance(v, str) and v.strip() and not is_unit_text(v):
                    w, u = normalise(v)
                    if w:
                        items.append((r, c, w, u, v))
                    if ":" in v or "=" in v:
                        head = re.split(r"[:=]", v, 1)[0]
                        w2, u2 = normalise(head)
                        if w2 and w2 != w:
                            items.append((r, c, w2, u2 or u, v))
            items.sort()
            self.index[t] = items

    def value_of(self, sheet: str, r: int, c: int) -> tuple[int, int, str] | None:
        """The value cell of the label at (r, c), and the unit of a unit cell beside it."""
        sd = self.wb.sheets[sheet]
        heads = self.headers.get(sheet, set())
        for dr, dc in ((0, 1), (1, 0)):
            rr, cc = r + dr, c + dc
            unit = ""
            for _ in range(4):
                if (rr, cc) in heads:
                    break
                if (rr, cc) in sd.formulas or _is_number(sd.constants.get((rr, cc))):
                    u = self._unit_beside(sd, rr, cc, dr, dc)
                    return rr, cc, unit or u
                v = sd.constants.get((rr, cc))
                if v is None or (isinstance(v, str) and not v.strip()):
                    break
                if isinstance(v, str) and (is_unit_text(v) or _EQ.match(v)):
                    unit = unit or unit_of(v)
                    rr, cc = rr + dr, cc + dc
                    continue
                break            # another label, or text
        return None

    @staticmethod
    def _unit_beside(sd: SheetData, r: int, c: int, dr: int, dc: int) -> str:
        v = sd.constants.get((r + dr, c + dc))
        if isinstance(v, str) and is_unit_text(v):
            return unit_of(v)
        return ""

    def find(self, sheet: str, patterns, *, exclude=(), unit: str | None = None,
             exclude_unit: str | None = None, rows: tuple | None = None) -> list[Found]:
        """Value cells of labels matching any of ``patterns`` (regexes over the normalised
        words, anchored at both ends), best match first."""
        out = []
        seen = set()
        for prio, pat in enumerate(patterns):
            rx = re.compile(rf"^(?:{pat})$")
            for (r, c, w, u, text) in self.index.get(sheet, []):
                if rows and not (rows[0] <= r <= rows[1]):
                    continue
                if not rx.match(w) or any(re.match(rf"^(?:{x})$", w) for x in exclude):
                    continue
                if unit is not None and u != unit:
                    continue
                if exclude_unit is not None and u == exclude_unit:
                    continue
                v = self.value_of(sheet, r, c)
                if v is None or (v[0], v[1]) in seen:
                    continue
                seen.add((v[0], v[1]))
                out.append(Found(sheet, v[0], v[1], "label", text, u or v[2]))
        return out

    def label_for(self, sheet: str, r: int, c: int) -> tuple[str, str]:
        """The label text of a value cell (left of it, else above it) and its unit."""
        sd = self.wb.sheets.get(sheet)
        if sd is None:
            return "", ""
        for dr, dc in ((0, -1), (-1, 0), (0, -2)):
            v = sd.constants.get((r + dr, c + dc))
            if isinstance(v, str) and v.strip() and not is_unit_text(v) and not _EQ.match(v):
                w, u = normalise(v)
                u = u or self._unit_beside(sd, r, c, -dr, -dc)
                return v.strip(), u
        return "", ""

    def by_name(self, name: str | None) -> Found | None:
        if not name:
            return None
        t = resolve_name(self.wb, name)
        if t is None or self.wb.sheet(t[0]) is None:
            return None
        return Found(self.wb.sheet(t[0]).title, t[1], t[2], "name", name)
