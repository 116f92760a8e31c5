"""Finding a time-step table by its formulas, wherever it sits and whatever it is called.

A table is a block of rows whose formulas repeat down their columns (one relative shape per
column). Its columns are told apart by what their formulas do:

* speed adds itself (the row above) to something times a step;
* height adds itself to speed times the same step;
* time steps by that step (previous + dt) or is n times it; its values rise uniformly;
* acceleration is what speed multiplies by the step; net force and mass are what acceleration
  divides; thrust compares the time with the burn time; drag reads the previous speed squared;
* feet are the height times 3.28 (or over 0.3048).

Headers (the text above the first row) confirm the columns and give their units
("Time (ms)"); a table typed in by hand, with no formulas, is found by its headers alone.
"""

from __future__ import annotations

import re
from collections import Counter, defaultdict
from dataclasses import dataclass, field
from itertools import repeat

from ..xlsx.reader import WorkbookData
from . import formula
from .locate import normalise

#: fewest repeated rows that make a table
MIN_ROWS = 8

HEADER_WORDS = {
    "step": r"n|step|steps|row|iteration|i|paso|k|step n|index|#",
    "time": r"t|time|times|tiempo|temps|zeit|time t|elapsed time|tiempo t",
    "thrust": r"(engine )?thrust( force)?|ft|empuje|f thrust|t|thrust t|motor thrust",
    "drag": r"drag( force)?|fd|d|arrastre|resistencia|air resistance|drag fd|f drag",
    "mass": r"mass|m|masa|mass m|rocket mass|current mass",
    "net": r"net( force)?|f|force|f net|fnet|fuerza neta|sum of forces|total force|net f",
    "acc": r"acc|acceleration|a|aceleracion|accel|acceleration a|acc a",
    "speed": r"speed|velocity|v|vel|velocidad|velocity v|speed v",
    "height": r"height|altitude|apogee|h|y|s|altura|elevation|position|alt|height h|"
              r"altitude y|altitude h|distance",
    "alt": r"height|altitude|apogee|h|y|altura|altitude y|alt",
    "rho": r"rho|air density( rho)?|density|densidad",
}


@dataclass
class FoundTable:
    sheet: str
    header_row: int | None
    columns: dict                   #: column key -> column number
    rows: list                      #: data row numbers
    units: dict = field(default_factory=dict)       #: column key -> unit from the header
    headers: dict = field(default_factory=dict)     #: column key -> header text
    shapes: dict = field(default_factory=dict)      #: column key -> dominant shape
    rep: dict = field(default_factory=dict)         #: column key -> (row, formula text)
    how: str = "formulas"
    missing: list = field(default_factory=list)

    def header_cells(self) -> set:
        if self.header_row is None:
            return set()
        return {(self.header_row, c) for c in self.columns.values()}


def _col_groups(wb: WorkbookData, sheet: str, ev=None):
    """column -> (dominant shape, rows with it, representative (row, text)).

    With the fast engine's evaluation, the shape (formula.shape) is computed once per engine
    shape key where that is exact (see _key_decides_shape), not once per cell."""
    sd = wb.sheets[sheet]
    engine_ids = (getattr(ev, "shape_keys", None) or {}).get(sheet) or {}
    bycol = defaultdict(list)
    for rc in sd.formulas:
        bycol[rc[1]].append(rc[0])
    out = {}
    shape = formula.shape
    texts = sd.formulas
    for c, rows in bycol.items():
        if len(rows) < MIN_ROWS:
            continue
        ids = list(map(engine_ids.get, zip(rows, repeat(c))))
        # one shape per engine key where that is exact; any other cell's shape on its own
        first = dict(zip(reversed(ids), range(len(ids) - 1, -1, -1)))  # id -> first position
        label_of: dict = {}
        for k, i in first.items():
            text = texts[(rows[i], c)]
            if k is not None and _key_decides_shape(text):
                label_of[k] = shape(text, rows[i], c)
        if len(label_of) == len(first):
            own = {}                            # every cell's shape is its key's
        else:
            own = {i: shape(texts[(r, c)], r, c)              # position -> its own shape
                   for i, (r, k) in enumerate(zip(rows, ids)) if k not in label_of}
        counts = Counter(ids)
        # shapes counted in the order of their first cell, so that most_common breaks a tie
        # as it did over the per-cell list: the shape met first
        totals: Counter = Counter()
        for _, label, n in sorted([(first[k], label, counts[k]) for k, label in label_of.items()]
                                  + [(i, label, 1) for i, label in own.items()]):
            totals[label] += n
        s, n = totals.most_common(1)[0]
        if n < MIN_ROWS:
            continue
        keys = {k for k, label in label_of.items() if label == s}
        if len(keys) == len(first):
            picked = list(rows)                 # every cell has the dominant shape
        else:
            picked = [r for r, k in zip(rows, ids) if k in keys] if keys else []
        if own:
            picked += [rows[i] for i, label in own.items() if label == s]
        picked.sort()
        mid = picked[len(picked) // 2]
        out[c] = (s, picked, (mid, texts[(mid, c)]))
    return out


_LOWER = re.compile(r"[a-z]")


def _key_decides_shape(text: str) -> bool:
    """Whether every formula with ``text``'s engine shape key (in its column) has its
    formula.shape: true when ``text`` has no "!", no "'" and no lower-case letter outside
    string literals. Then the engine's references (engine.core._CELL, outside literals) are
    exactly formula.shape's (which also reads sheet-qualified, quoted and lower-case ones),
    and one key means one text but for relative references shifted alike, which formula.shape
    writes as the same offsets. All formulas of one key share these three properties: they sit
    in the text between references, which the key holds verbatim."""
    return "!" not in text and "'" not in text and \
        _LOWER.search(formula.strip_strings(text)) is None


def _rel_refs(wb, sheet, row, col, text, table_cols):
    """(in-table refs as (col, row offset), outside cell refs)."""
    inside, outside = [], []
    for ref in formula.refs(wb, sheet, text):
        if not ref.is_cell:
            continue
        if ref.sheet == sheet and ref.c1 in table_cols and not ref.row_abs \
                and abs(ref.r1 - row) <= 2:
            inside.append((ref.c1, ref.r1 - row))
        else:
            outside.append((ref.sheet, ref.r1, ref.c1))
    return inside, outside


def find_tables(wb: WorkbookData, sheet: str, ev=None) -> list[dict]:
    """Blocks of filled-down columns: [{col: (shape, rows, rep)}], largest first."""
    groups = _col_groups(wb, sheet, ev)
    blocks: list[dict] = []
    for c in sorted(groups):
        s, rows, rep = groups[c]
        lo, hi = rows[0], rows[-1]
        for b in blocks:
            blo = min(v[1][0] for v in b.values())
            bhi = max(v[1][-1] for v in b.values())
            overlap = min(hi, bhi) - max(lo, blo)
            if overlap >= 0.5 * min(hi - lo, bhi - blo) and overlap > 0:
                b[c] = groups[c]
                break
        else:
            blocks.append({c: groups[c]})
    blocks.sort(key=lambda b: -sum(len(v[1]) for v in b.values()))
    return blocks


def classify(wb: WorkbookData, ev, sheet: str, block: dict, kind: str = "numerical"):
    """Column keys of one block by what its formulas do; returns FoundTable or None."""
    cols = set(block)
    info = {}
    for c, (s, rows, (r, text)) in block.items():
        inside, outside = _rel_refs(wb, sheet, r, c, text, cols)
        info[c] = (inside, outside, text, r)
    recurrent = [c for c in cols if (c, -1) in info[c][0]]
    keys: dict[str, int] = {}
    # height adds speed (another recurrent column) times a step; speed does not read height
    for c in recurrent:
        others = {cc for cc, dr in info[c][0] if cc != c and cc in recurrent}
        for o in others:
            o_reads = {cc for cc, _ in info[o][0]}
            if c not in o_reads or kind == "web":
                if "height" not in keys:
                    keys["height"], keys["speed"] = c, o
    if "height" not in keys:
        return None
    # time: rises uniformly; referenced by the thrust test; or previous + constant
    first = min(min(v[1]) for v in block.values())
    last = max(max(v[1]) for v in block.values())
    sd0 = wb.sheets[sheet]
    if first - 1 >= 1 and not any(isinstance(sd0.constants.get((first - 1, c)), str)
                                  for c in cols) and any(
            (first - 1, c) in sd0.formulas or _isnum(sd0.constants.get((first - 1, c)))
            for c in cols):
        first -= 1     # row 0 is often typed or written differently
    data_rows = list(range(first, last + 1))
    # trim leading rows without a number in the speed column
    spc = keys["speed"]
    while data_rows and not _isnum(ev.get(sheet, data_rows[0], spc)) and \
            (data_rows[0], spc) not in wb.sheets[sheet].formulas:
        data_rows.pop(0)
    candidates = []
    sd = wb.sheets[sheet]
    for c in sorted(cols | _typed_cols(sd, data_rows)):
        if c in (keys["height"], keys["speed"]):
            continue
        head = _column(ev, sheet, c, data_rows[:20])
        if not head or not all(_isnum(v) for v in head):
            continue
        if any(b - a <= 0 for a, b in zip(head, head[1:])):
            continue                # not rising in its first rows (min(d) below is <= 0)
        vals = _column(ev, sheet, c, data_rows)
        nums = _numbers(vals)
        if len(nums) < MIN_ROWS:
            continue
        d = [b - a for a, b in zip(nums, nums[1:])]
        if not d or min(d) <= 0:
            continue
        step = sorted(d)[len(d) // 2]
        uniform = sum(1 for x in d if abs(x - step) <= 1e-6 * max(abs(step), 1e-12)) \
            >= 0.8 * len(d)
        if uniform:
            integer = all(abs(x - round(x)) < 1e-9 for x in nums[:20]) and abs(step - 1) < 1e-9
            candidates.append((integer, c, step))
    for integer, c, step in sorted(candidates):
        if not integer and "time" not in keys:
            keys["time"] = c
        elif integer and "step" not in keys:
            keys["step"] = c
    if "time" not in keys and "step" in keys:
        # a time column of integers: milliseconds with a step of 1 ms would land here
        pass
    sp = keys["speed"]
    # acceleration: what speed reads in its own row
    sp_reads = [cc for cc, dr in info[sp][0] if cc != sp and dr == 0]
    if len(sp_reads) == 1:
        keys["acc"] = sp_reads[0]
    if "acc" in keys and keys["acc"] in info:
        ac = keys["acc"]
        a_reads = [cc for cc, dr in info[ac][0] if cc != ac and dr == 0]
        text, r = info[ac][2], info[ac][3]
        denom = set()
        for m in re.finditer(r"/\s*\(?\s*(\$?[A-Za-z]{1,3}\$?\d+)", formula.strip_strings(text)):
            for ref in formula.refs(wb, sheet, m.group(1)):
                denom.add(ref.c1)
        for cc in a_reads:
            if cc in denom:
                keys.setdefault("mass", cc)
            else:
                keys.setdefault("net", cc)
    used = set(keys.values())
    for c in sorted(cols - used):
        inside = info[c][0] if c in info else []
        text = info[c][2] if c in info else ""
        reads = {(cc, dr) for cc, dr in inside}
        if "time" in keys and (keys["time"], 0) in reads and re.search(r"IF\s*\(", text, re.I) \
                and "thrust" not in keys and ("mass" not in keys or keys.get("mass") != c):
            if "mass" not in keys and "*" not in text and \
                    _two_levels_mass(ev, sheet, c, data_rows):
                keys["mass"] = c
            else:
                keys["thrust"] = c
        elif (sp, -1) in reads and "drag" not in keys and kind == "numerical":
            keys["drag"] = c
        elif (sp, -1) in reads and "drag" not in keys and kind == "web":
            keys["drag"] = c
        elif kind == "web" and (keys["height"], -1) in reads and "EXP" in text.upper():
            keys["rho"] = c
        elif (keys["height"], 0) in reads and "feet" not in keys and kind == "numerical":
            vals = [(ev.get(sheet, r, c), ev.get(sheet, r, keys["height"])) for r in data_rows]
            ratios = [a / b for a, b in vals if _isnum(a) and _isnum(b) and abs(b) > 1e-9]
            if ratios and abs(sorted(ratios)[len(ratios) // 2] - 3.28084) < 0.01:
                keys["feet"] = c
    # mass as a column the net force reads, when acceleration read only net
    if "mass" not in keys and "net" in keys and keys["net"] in info:
        for cc, dr in info[keys["net"]][0]:
            if dr == 0 and cc not in keys.values() and "*" not in info.get(cc, ("", "", ""))[2] \
                    and _two_levels_mass(ev, sheet, cc, data_rows):
                keys["mass"] = cc
    if "net" in keys and "thrust" not in keys and keys["net"] in info:
        for cc, dr in info[keys["net"]][0]:
            if dr == 0 and cc not in keys.values():
                keys["thrust"] = cc
                break
    shapes = {k: block[c][0] for k, c in keys.items() if c in block}
    reps = {k: block[c][2] for k, c in keys.items() if c in block}
    return FoundTable(sheet, None, keys, data_rows, shapes=shapes, rep=reps)


def _two_levels_mass(ev, sheet, c, rows) -> bool:
    nums = _numbers(_column(ev, sheet, c, rows))
    return bool(nums) and all(0 < v < 50 for v in nums) and \
        len({round(v, 9) for v in nums}) <= 3


def _typed_cols(sd, rows) -> set:
    if not rows:
        return set()
    mid = rows[len(rows) // 2]
    return {c for (r, c), v in sd.constants.items() if r == mid and _isnum(v)}


def _column(ev, sheet, col, rows) -> list:
    """[ev.get(sheet, r, col) for r in rows]."""
    column = getattr(ev, "column", None)
    if column is not None:
        return column(sheet, col, rows)
    return [ev.get(sheet, r, col) for r in rows]


def _numbers(vals) -> list:
    """[float(v) for v in vals if _isnum(v)], with the common case (a finite float: v - v is
    0.0 for those alone) tested inline."""
    return [v if type(v) is float else float(v) for v in vals
            if (v - v == 0.0 if type(v) is float else _isnum(v))]


def _isnum(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and v == v \
        and v not in (float("inf"), float("-inf"))


def read_headers(wb: WorkbookData, table: FoundTable, kind: str = "numerical") -> None:
    """The header row above the first data row: texts, units, and columns the formulas did
    not identify (matched by header words)."""
    sd = wb.sheets[table.sheet]
    first = table.rows[0]
    for hr in range(first - 1, max(first - 4, 0), -1):
        texts = {c: v for (r, c), v in sd.constants.items() if r == hr and isinstance(v, str)
                 and v.strip()}
        if len(texts) >= 2 and any(c in texts for c in table.columns.values()):
            table.header_row = hr
            break
    else:
        return
    texts = {c: v for (r, c), v in sd.constants.items() if r == table.header_row
             and isinstance(v, str) and v.strip()}
    for key, c in table.columns.items():
        if c in texts:
            table.headers[key] = texts[c].strip()
            table.units[key] = normalise(texts[c])[1]
    taken = set(table.columns.values())
    lo, hi = min(taken) - 2, max(taken) + 2
    texts = {c: v for c, v in texts.items() if lo <= c <= hi}
    keys = ("step", "time", "thrust", "drag", "mass", "net", "acc", "speed",
            "alt" if kind == "web" else "height", "rho" if kind == "web" else "feet")
    for c, text in sorted(texts.items()):
        if c in taken:
            continue
        w, u = normalise(text)
        for key in keys:
            if key in table.columns or key == "feet":
                continue
            pat = HEADER_WORDS.get(key)
            if pat and re.match(rf"^(?:{pat})$", w) and u != "ft":
                table.columns[key] = c
                table.headers[key] = text.strip()
                table.units[key] = u
                taken.add(c)
                break
        else:
            if u == "ft" and "feet" not in table.columns and kind == "numerical":
                table.columns["feet"] = c
                table.headers["feet"] = text.strip()
                table.units["feet"] = u


def by_headers(wb: WorkbookData, sheet: str, kind: str = "numerical",
               exclude_rows: set | None = None) -> FoundTable | None:
    """A table found by its header row alone (typed in, or its formulas deleted)."""
    sd = wb.sheets[sheet]
    rows: dict[int, list] = defaultdict(list)
    for (r, c), v in sd.constants.items():
        if isinstance(v, str) and v.strip():
            rows[r].append((c, v))
    need = ("time", "speed", "alt" if kind == "web" else "height")
    best = None
    for r, cells in rows.items():
        cols = {}
        for c, text in sorted(cells):
            w, u = normalise(text)
            for key in ("time", "speed", "alt" if kind == "web" else "height", "thrust",
                        "drag", "mass", "net", "acc", "step"):
                if key in cols:
                    continue
                if re.match(rf"^(?:{HEADER_WORDS[key]})$", w) and u != "ft":
                    cols[key] = c
                    break
        if all(k in cols for k in need) and (best is None or len(cols) > len(best[1])):
            best = (r, cols)
    if best is None:
        return None
    hr, cols = best
    # data rows: below the header while any table column holds a number or a formula,
    # and a blank run of no more than a few rows
    data = []
    r = hr + 1
    gap = 0
    limit = max(sd.max_row, hr + 1)
    formulas, constants, table_cols = sd.formulas, sd.constants, list(cols.values())
    while r <= limit and gap < 3:
        filled = False                  # any table column holds a formula or a number
        for c in table_cols:
            if (r, c) in formulas or _isnum(constants.get((r, c))):
                filled = True
                break
        if filled:
            data.append(r)
            gap = 0
        elif any(isinstance(constants.get((r, c)), str) for c in table_cols):
            break
        else:
            gap += 1
        r += 1
    if not data:
        data = [hr + 1]
    t = FoundTable(sheet, hr, cols, list(range(data[0], data[-1] + 1)), how="headers")
    texts = dict(rows[hr])
    for k, c in cols.items():
        t.headers[k] = texts.get(c, "").strip()
        t.units[k] = normalise(texts.get(c, ""))[1]
    return t


def locate_table(wb: WorkbookData, ev, sheet: str, kind: str = "numerical") -> FoundTable | None:
    """The sheet's time-step table: by its formulas first, else by its headers."""
    for block in find_tables(wb, sheet, ev):
        t = classify(wb, ev, sheet, block, kind)
        if t is not None:
            read_headers(wb, t, kind)
            hdr = by_headers(wb, sheet, kind)
            if hdr is not None and hdr.rows and t.rows and hdr.rows[-1] > t.rows[-1] and \
                    hdr.header_row is not None and t.header_row == hdr.header_row:
                t.rows = list(range(t.rows[0], hdr.rows[-1] + 1))
            return t
    return by_headers(wb, sheet, kind)
