"""A workbook read as a program, for copy detection: fingerprints that survive the disguises a
copier tries (tabs reordered, rows inserted, cells moved, labels retyped, a LibreOffice re-save).

* **Sheets by role.** A sheet is named by what the validator found on it, not by its title or
  tab position: the part whose time-step table sits there (the report's ``tables``), else the
  part most of its checks belong to, else ``other``.
* **Formulas normalised.** Every reference becomes what it points at: an input by its role
  (``@cd``), a cell of the same fill-down block as an R1C1 offset, a column of a fill-down
  block elsewhere by that column's shape and the offsets from its ends, any other formula
  cell by the shape of its formula, a typed number as ``K``, text as ``S``, an empty cell
  as ``E``, a range by its size. Numbers are written by value (``1E-6`` and ``0.000001`` are
  one number), function prefixes (``_xlfn.``), ``$``, quotes, case and spaces are dropped: so
  Excel's and LibreOffice's serialisations of one formula are equal.
* **Fingerprints.** Each fill-down column's shape once (``columns``), the multiset of the other
  formulas' shapes (``shapes``), and the multiset of typed numbers (``constants``; a run of
  numbers down a column, such as typed time steps, is one item). Each item is its sheet role
  and a short hash, with its count: by sheet role and never by position.

The fill-down blocks come from the fast engine's shape keys (cells of one key in a column were
filled from one another) where the evaluation has them, else from each formula's R1C1 shape.
"""

from __future__ import annotations

import functools
import hashlib
import math
import re
from collections import Counter, defaultdict

from ..engine.address import col_index
from ..xlsx.reader import resolve_name
from . import formula

#: Fewest cells of one shape down a column that make a fill-down column.
MIN_RUN = 5
#: Fewest numbers typed in consecutive rows of a column that count as one run of numbers.
MIN_NUMBER_RUN = 5
_PREFIX = re.compile(r"_xl(?:fn|ws)\.", re.I)
_SPACE = re.compile(r"\s+")


def _h(text: str) -> str:
    return hashlib.blake2b(text.encode("utf-8"), digest_size=8).hexdigest()


def _item(role: str, text: str) -> str:
    """One fingerprint item: its sheet role in the clear (so that copy detection can compare
    part by part), then the hash of what it is."""
    return f"{role}:{_h(role + chr(31) + text)}"


def item_role(item: str) -> str:
    """The sheet role of a fingerprint item ("" for an item without one)."""
    head, sep, _ = item.partition(":")
    return head if sep else ""


def _num(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def sheet_roles(wb, rep) -> dict[str, str]:
    """Each sheet's role: the part whose table the validator found on it, else the part most
    of the checks on it belong to, else "other"."""
    roles: dict[str, str] = {}
    for part, table in (getattr(rep, "tables", None) or {}).items():
        if table is not None and table.sheet in wb.sheets:
            roles.setdefault(table.sheet, part)
    votes: dict[str, Counter] = defaultdict(Counter)
    for c in getattr(rep, "checks", None) or ():
        if c.sheet in wb.sheets and c.part and c.part != "integrity":
            votes[c.sheet][c.part] += 1
    for title in wb.sheets:
        if title not in roles:
            roles[title] = votes[title].most_common(1)[0][0] if votes[title] else "other"
    return roles


class _Book:
    """What normalising needs of one workbook: roles, inputs, fill-down columns."""

    def __init__(self, wb, rep, shape_keys: dict | None):
        self.wb = wb
        self.roles = sheet_roles(wb, rep)
        self.inputs: dict = {}
        for cells in (getattr(rep, "input_cells", None) or {}).values():
            for role, found in cells.items():
                if found is not None and getattr(found, "sheet", None) in wb.sheets:
                    self.inputs.setdefault((found.sheet, found.row, found.col), role)
        self.runs: dict = {}          # (sheet, col) -> [(first row, last row, column id)]
        self.in_run: dict = {}        # (sheet, row, col) -> (first row, last row)
        self.groups: list = []        # (sheet, col, rows) of each fill-down column
        for title, sd in wb.sheets.items():
            ids = (shape_keys or {}).get(title) or {}
            bycol: dict = defaultdict(lambda: defaultdict(list))
            for (r, c), text in sd.formulas.items():
                k = ids.get((r, c))
                bycol[c][k if k is not None else formula.shape(text, r, c)].append(r)
            for c, groups in bycol.items():
                for rows in groups.values():
                    if len(rows) < MIN_RUN:
                        continue
                    rows.sort()
                    first, last = rows[0], rows[-1]
                    rep_row = rows[len(rows) // 2]
                    shape = _plain(formula.shape(sd.formulas[(rep_row, c)], rep_row, c))
                    ident = _h(self.roles[title] + "\x1f" + shape)
                    self.runs.setdefault((title, c), []).append((first, last, ident))
                    for r in rows:
                        self.in_run[(title, r, c)] = (first, last)
                    self.groups.append((title, c, rows))

    def _run_of(self, sheet: str, row: int, col: int):
        for first, last, ident in self.runs.get((sheet, col), ()):
            if first <= row <= last:
                return first, last, ident
        return None

    def target(self, sheet: str, row: int, col: int, t_sheet: str | None, r1: int, c1: int,
               r2: int, c2: int) -> str:
        """The token a reference from (sheet, row, col) to a cell or range becomes."""
        if t_sheet is None:
            return "#REF"
        role = self.roles.get(t_sheet, "other")
        if r1 == r2 and c1 == c2 and (t_sheet, r1, c1) in self.inputs:
            return "@" + self.inputs[(t_sheet, r1, c1)]
        run = self._run_of(t_sheet, r1, c1)
        if run is not None and r2 <= run[1]:
            own = self.in_run.get((sheet, row, col)) if sheet == t_sheet else None
            if own is not None and own[0] <= r1 <= own[1]:     # the same block: an offset
                tail = "" if (r1, c1) == (r2, c2) else f":R[{r2 - row}]C[{c2 - col}]"
                return f"R[{r1 - row}]C[{c1 - col}]{tail}"
            width = "" if c1 == c2 else f"x{c2 - c1 + 1}"
            return f"{role}:{run[2]}[{r1 - run[0]}:{r2 - run[1]}]{width}"
        if r1 != r2 or c1 != c2:
            return f"{role}:RANGE{r2 - r1 + 1}x{c2 - c1 + 1}"
        sd = self.wb.sheets[t_sheet]
        text = sd.formulas.get((r1, c1))
        if text is not None:
            return "F" + _h(role + "\x1f" + _skeleton(text))[:8]
        v = sd.constants.get((r1, c1))
        if v is None:
            return "E"
        return "K" if _num(v) else "S"

    def normalise(self, sheet: str, row: int, col: int, text: str) -> str:
        """``text`` (the formula of that cell) with every reference replaced by its token."""
        body = formula.strip_strings(text)
        spans = []
        for sh, c1, r1, c2, r2, a, b in formula._raw_refs(text):
            t_sheet = sheet if sh is None else formula._sheet_title(self.wb, sh)
            rr1, cc1 = int(r1.lstrip("$")), col_index(c1.lstrip("$").upper())
            rr2 = int(r2.lstrip("$")) if r2 else rr1
            cc2 = col_index(c2.lstrip("$").upper()) if c2 else cc1
            spans.append((a, b, self.target(sheet, row, col, t_sheet, min(rr1, rr2),
                                            min(cc1, cc2), max(rr1, rr2), max(cc1, cc2))))
        if self.wb.names:
            for m in formula._NAME.finditer(body):
                if any(a <= m.start() < b for a, b, _ in spans):
                    continue
                word = m.group(1)
                if word.upper() not in self.wb.names:
                    continue
                t = resolve_name(self.wb, word)
                if t is None:
                    continue
                title = formula._sheet_title(self.wb, t[0])
                spans.append((m.start(), m.end(), self.target(sheet, row, col, title, *t[1:])))
        spans.sort()
        out, at = [], 0
        for a, b, token in spans:
            out.append(_plain(body[at:a]))
            out.append(token)
            at = b
        out.append(_plain(body[at:]))
        return "".join(out)


_NAME_OR_REF = re.compile(formula._REF.pattern + "|" + formula._NAME.pattern)


@functools.lru_cache(maxsize=8192)
def _skeleton(text: str) -> str:
    """A formula without its references (each one "R"): what a formula cell computes, the
    same wherever it and the cells it reads were moved."""
    return _plain(_NAME_OR_REF.sub("R", formula.strip_strings(text)))


def _number(m: re.Match) -> str:
    return repr(float(m.group(0)))


def _plain(text: str) -> str:
    """Formula text as both spreadsheets would write it: numbers by value, no function
    prefixes, no $ or quotes, upper case, no spaces."""
    text = _PREFIX.sub("", text)
    text = formula._NUMBER.sub(_number, text)
    return _SPACE.sub("", text).replace("$", "").replace("'", "").upper()


def fingerprint(wb, rep, shape_keys: dict | None = None) -> dict:
    """The structural fingerprint of one workbook: {"columns", "shapes", "constants"}, each
    {item hash: count}."""
    book = _Book(wb, rep, shape_keys)
    columns: Counter = Counter()
    shapes: Counter = Counter()
    constants: Counter = Counter()
    for title, c, rows in book.groups:
        r = rows[len(rows) // 2]
        norm = book.normalise(title, r, c, wb.sheets[title].formulas[(r, c)])
        columns[_item(book.roles[title], norm)] += 1
    for title, sd in wb.sheets.items():
        role = book.roles[title]
        for (r, c), text in sd.formulas.items():
            if (title, r, c) in book.in_run:
                continue
            shapes[_item(role, book.normalise(title, r, c, text))] += 1
        bycol: dict = defaultdict(list)
        for (r, c), v in sd.constants.items():
            if _num(v):
                bycol[c].append((r, float(v)))
        for c, cells in bycol.items():
            cells.sort()
            i = 0
            while i < len(cells):
                j = i
                while j + 1 < len(cells) and cells[j + 1][0] == cells[j][0] + 1:
                    j += 1
                if j - i + 1 >= MIN_NUMBER_RUN:
                    first, second = cells[i][1], cells[i + 1][1]
                    step = round(second - first, 12)
                    uniform = all(abs((cells[k + 1][1] - cells[k][1]) - step) <= 1e-9 *
                                  max(1.0, abs(step)) for k in range(i, j))
                    key = (f"run {first!r} {step!r} {j - i + 1}" if uniform else
                           "values " + " ".join(repr(v) for _, v in cells[i:j + 1]))
                    constants[_item(role, key)] += 1
                else:
                    for _, v in cells[i:j + 1]:
                        constants[_item(role, repr(v))] += 1
                i = j + 1
    return {"columns": dict(columns), "shapes": dict(shapes), "constants": dict(constants)}
