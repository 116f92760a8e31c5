"""Field Log part (Table 1): each statistic against the same statistic of its data column.

The data region is the block of rows under the header row, found by the header and the rows
that hold launch data, not by where a blank cell first appears. A launch whose value is not a
number ("?") is not data; COUNT, AVERAGE, STDEV, MIN and MAX skip it as the sheet's own
functions do.
"""

from __future__ import annotations

import math
import re

from ...model.fieldlog import COLUMNS as LOG_COLUMNS
from ...model.fieldlog import column_stats
from ...sheets import layout
from .. import formula, rubric
from ..locate import words
from ..report import is_num
from .common import no_sheet, sheet_for

PART = "fieldlog"
TITLE = "Field Log"


def check(ctx, base) -> None:
    W = rubric.FIELDLOG_CHECKS["statistic"]
    rep = ctx.report
    sheet = sheet_for(ctx, None, ("field log", "field data", "launch data", "table 1",
                                  "flight log", "flight data", "datos de vuelo", "datos",
                                  "launches", "log"))
    if sheet is None:
        counts = {t: len(_stat_cells(ctx, t)) for t in ctx.wb.sheets}
        best = max(counts, key=counts.get) if counts else None
        if best is not None and counts[best] >= 5:
            sheet = best
    if sheet is None:
        for key, label, unit in LOG_COLUMNS:
            f = ctx.labels.by_name(layout.field_log_name(key, "mean"))
            if f is not None:
                sheet = f.sheet
                break
    slots = [(key, label, unit, stat, attr) for key, label, unit in LOG_COLUMNS
             for stat, _, attr in layout.FIELD_LOG_STATS]
    if sheet is None:
        no_sheet(rep, PART, [(f"{TITLE}: {label} {stat.lower()}", W)
                             for key, label, unit, stat, attr in slots],
                 "no Field Log sheet found: looked for a sheet named Field Log and the defined "
                 "names FieldLog_*.", "not checked: no Field Log.")
        return
    sd = ctx.wb.sheets[sheet]
    by_formula = _stat_cells(ctx, sheet)
    for key, label, unit, stat, attr in slots:
        f = ctx.labels.by_name(layout.field_log_name(key, attr))
        if f is not None and f.sheet != sheet:
            f = None
        if f is None and (key, attr) in by_formula:
            f, values = by_formula[(key, attr)]
        elif f is None:
            rep.add(f"{TITLE}: {label} {stat.lower()}", sheet, None, None, None, False,
                    f"{label} {stat.lower()}: not found (looked for the defined name "
                    f"{layout.field_log_name(key, attr)}).", category=PART, part=PART, weight=W)
            continue
        else:
            values = _data(ctx, sheet, sd, f)
        expected = getattr(column_stats(values), attr)
        if isinstance(expected, float) and not math.isfinite(expected):
            expected = None
        ctx.check_value(PART, TITLE, f"{label} {stat.lower()}", f,
                        float(expected) if expected is not None else None,
                        "" if attr == "count" else unit, weight=W)


def _data(ctx, sheet, sd, f) -> list[float]:
    """The numbers of the data rows in the statistic's column: the rows between the header
    row and the first statistic row that carry launch data in the row's first columns."""
    top = layout.FIELD_LOG_HEADER_ROW + 1
    stats_rows = set()
    for (r, c), text in sd.formulas.items():
        if c == f.col and r > top and any(fn in text.upper() for fn in
                                          ("COUNT(", "AVERAGE(", "STDEV", "MIN(", "MAX(")):
            stats_rows.add(r)
    bottom = min(stats_rows) if stats_rows else f.row
    out = []
    for r in range(top, bottom):
        v = sd.constants.get((r, f.col))
        if (r, f.col) in sd.formulas:
            v = ctx.ev.get(sheet, r, f.col)
        if is_num(v):
            out.append(float(v))
    return out


_STAT = re.compile(r"^=\s*(COUNT|AVERAGE|STDEV|STDEV\.S|STDEVA|MIN|MAX)\s*\((.*)\)\s*$", re.I)
_ATTR = {"COUNT": "count", "AVERAGE": "mean", "STDEV": "stdev", "STDEV.S": "stdev",
         "STDEVA": "stdev", "MIN": "minimum", "MAX": "maximum"}


def _quantity(text: str):
    """The Table 1 column a header names ("Apogee (m)", "Max. speed")."""
    w = words(text)
    best = None
    for key, label, unit in LOG_COLUMNS:
        lw = words(label)
        if w == lw or w.startswith(lw) or (lw in w and len(lw) > 6):
            if best is None or len(lw) > best[0]:
                best = (len(lw), key)
    return best[1] if best else None


def _heading_before(sd, start: int, at):
    """The nearest text naming a quantity before position ``start`` of a line of cells, going
    back to 1 (``at(i)`` is the cell at position i): (position, text), or None."""
    for i in range(start - 1, 0, -1):
        v = sd.constants.get(at(i))
        if isinstance(v, str) and v.strip() and _quantity(v):
            return i, v
    return None


def _stat_cells(ctx, sheet) -> dict:
    """{(column key, statistic): (Found, data values)} from the sheet's own statistic
    formulas; the data line is the whole row or column from its header to the statistics,
    whatever range the formula itself covers."""
    from ..locate import Found
    sd = ctx.wb.sheets[sheet]
    out = {}
    stats = []
    for (r, c), text in sd.formulas.items():
        m = _STAT.match(text)
        if not m:
            continue
        rs = [x for x in formula.refs(ctx.wb, sheet, m.group(2)) if not x.is_cell]
        if len(rs) != 1 or rs[0].sheet != sheet:
            continue
        stats.append((r, c, _ATTR[m.group(1).upper()], rs[0]))
    stat_rows = {r for r, c, _, _ in stats}
    stat_cols = {c for r, c, _, _ in stats}
    for r, c, attr, rg in stats:
        if rg.c1 == rg.c2:          # a column of data
            col = rg.c1
            head = _heading_before(sd, rg.r1, lambda i: (i, col))
            if head is None:
                continue
            bottom = min([x for x in stat_rows if x > head[0]] or [r])
            cells = [(x, col) for x in range(head[0] + 1, bottom)]
        else:                       # a row of data (Table 1 transposed)
            row = rg.r1
            head = _heading_before(sd, rg.c1, lambda i: (row, i))
            if head is None:
                continue
            right = min([x for x in stat_cols if x > head[0]] or [c])
            cells = [(row, x) for x in range(head[0] + 1, right)]
        key = _quantity(head[1])
        values = []
        for (rr, cc) in cells:
            v = ctx.ev.get(sheet, rr, cc) if (rr, cc) in sd.formulas else \
                sd.constants.get((rr, cc))
            if is_num(v):
                values.append(float(v))
        if (key, attr) not in out:
            lab, un = ctx.labels.label_for(sheet, r, c)
            out[(key, attr)] = (Found(sheet, r, c, "role", lab, un), values)
    return out
