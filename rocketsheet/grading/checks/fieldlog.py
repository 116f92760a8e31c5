"""Field Log part (Table 1): each statistic against the same statistic of its data column.

The data region is the block of rows under the header row, found by the header and the rows
that hold launch data, not by where a blank cell first appears. A launch whose value is not a
number ("?") is not data; COUNT, AVERAGE, STDEV, MIN and MAX skip it as the sheet's own
functions do.
"""

from __future__ import annotations

import math

from ... import layout
from ...fieldlog import COLUMNS as LOG_COLUMNS
from ...fieldlog import column_stats
from .. import rubric
from ..report import is_num
from .common import sheet_for

PART = "fieldlog"
TITLE = "Field Log"


def check(ctx, base) -> None:
    W = rubric.FIELDLOG_CHECKS["statistic"]
    rep = ctx.report
    sheet = sheet_for(ctx, None, ("field log", "field data", "launch data", "table 1",
                                  "flight log"))
    if sheet is None:
        for key, label, unit in LOG_COLUMNS:
            f = ctx.labels.by_name(layout.field_log_name(key, "mean"))
            if f is not None:
                sheet = f.sheet
                break
    slots = [(key, label, unit, stat, attr) for key, label, unit in LOG_COLUMNS
             for stat, _, attr in layout.FIELD_LOG_STATS]
    if sheet is None:
        for i, (key, label, unit, stat, attr) in enumerate(slots):
            c = rep.add(f"{TITLE}: {label} {stat.lower()}", None, None, None, None, False,
                        "no Field Log sheet found: looked for a sheet named Field Log and the "
                        "defined names FieldLog_*." if i == 0 else "not checked: no Field Log.",
                        category=PART, part=PART, weight=W)
            c.downstream = i > 0
        return
    sd = ctx.wb.sheets[sheet]
    for key, label, unit, stat, attr in slots:
        f = ctx.labels.by_name(layout.field_log_name(key, attr))
        if f is not None and f.sheet != sheet:
            f = None
        if f is None:
            rep.add(f"{TITLE}: {label} {stat.lower()}", sheet, None, None, None, False,
                    f"{label} {stat.lower()}: not found (looked for the defined name "
                    f"{layout.field_log_name(key, attr)}).", category=PART, part=PART, weight=W)
            continue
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
