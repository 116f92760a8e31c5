"""A table's result cells, by what they read and what they hold.

The apogee is the formula cell outside the table that reads the height column and holds its
largest value (MAX over one column or over several blocks, a LARGE, an INDEX/MATCH of the
max ...); the time of apogee reads the time column and holds the time of that row; the max
speed and max acceleration hold the largest speed and acceleration. A cell that reads the
column and holds something else (the last row's height) is still a candidate, named by its
label; a cell that holds the right number but reads nothing of the table is no result at all.
"""

from __future__ import annotations

import math

from . import vocabulary
from .locate import normalise
from .report import is_num
from .roles import label_of

FT_PER_M = 3.28084
LABELS = {
    "apogee": r"apogee( height| altitude)?( m| meters| metres)?|max(imum)? (height|altitude)|"
              r"peak (height|altitude)|highest point|apogeo|altura maxima|apogee h max|h max|"
              r"predicted apogee|apogee numerical|numerical apogee|gipfelhohe|max(imale)? hohe|"
              r"apogee :|apogee",
    "apogee_time": r"time (of|at|to) apogee|apogee time|t apogee|time to peak|"
                   r"tiempo (de|al) apogeo|zeit (der|bis zur) gipfelhohe|zeitpunkt.*",
    "max_speed": r"max(imum)?\.? (speed|velocity)|peak (speed|velocity)|v ?max|"
                 r"velocidad maxima|max(imale)? geschwindigkeit|hochstgeschwindigkeit",
    "max_acc": r"max(imum)?\.? acceleration|peak acceleration|a ?max|aceleracion maxima|"
               r"max(imale)? beschleunigung",
}


def _num(v):
    return float(v) if isinstance(v, (int, float)) and not isinstance(v, bool) and \
        math.isfinite(v) else None


def _close(a, b, rel=1e-9):
    return a is not None and b is not None and abs(a - b) <= rel * max(1.0, abs(b))


def _labelled(program, cell, key) -> bool:
    import re
    words = normalise(label_of(program, cell))[0]
    return bool(words) and re.match(rf"^(?:{LABELS[key]})$", words) is not None


def _in_feet(program, cell) -> bool:
    """Whether a cell's label says it holds the apogee in feet."""
    import re
    words, unit = normalise(label_of(program, cell))
    text = label_of(program, cell).lower()
    return (unit == "ft" or re.search(r"\b(feet|ft)\b", text) is not None) and \
        re.search(r"apogee|altitude|height|max", text) is not None


def find_results(program, table, scale: dict | None = None) -> dict:
    """{key: cell} of the result cells (apogee, apogee_time, max_speed, max_acc, and
    apogee_ft where a cell holds the apogee in feet)."""
    mine = table.all_cells()
    hkey = "alt" if "alt" in table.cells else "height"
    cols = {k: [x for x in table.column(hkey if k == "height" else k) if x is not None]
            for k in ("height", "speed", "acc", "time", "feet")}
    outside = program.left_out(mine)
    readers = {k: program.readers(v, outside) for k, v in cols.items()}
    values = {k: [_num(program.value(x)) if x is not None else None
                  for x in table.column(hkey if k == "height" else k)]
              for k in ("height", "speed", "acc", "time")}
    out: dict = {}
    hs = values["height"]
    idx = [i for i, v in enumerate(hs) if v is not None]
    top = max(idx, key=lambda i: hs[i]) if idx else None
    h_max = hs[top] if top is not None else None
    cand_h = sorted(readers["height"] | readers["feet"])
    # a cell of a filled-down helper column (IF(V >= 0, H, "")) holds one row's height,
    # not the apogee, unless it is a running maximum (it reads the cell above it)
    direct = [x for x in cand_h if _close(_num(program.value(x)), h_max) and not (
        _in_run(program, x) and (x[0], x[1] - 1, x[2]) not in program.reads(x))]
    # a helper column over the heights (an apex flag IF(v crosses 0, h, ""), an altitude
    # above sea level h + elevation) read whole by the apogee cell (MAX(N:N) - elevation)
    helpers = set(readers["height"])
    over_helpers = sorted(program.readers(helpers, outside))
    direct += sorted(y for y in over_helpers if y not in direct and
                     y not in helpers and _close(_num(program.value(y)), h_max) and
                     len(helpers.intersection(program.reads(y))) >= 3)
    # a running maximum down a column, MAX(O_prev, H): its cells from the apogee's row on all
    # hold the apogee, and only its last is the table's (on other inputs the apogee moves);
    # a labelled cell that links to it is the apogee cell
    direct = _last_of_runs(program, direct)
    direct += sorted(y for y in program.readers(set(direct), outside) if y not in direct and
                     _close(_num(program.value(y)), h_max) and _labelled(program, y, "apogee"))
    feet = [x for x in cand_h if h_max is not None and
            _close(_num(program.value(x)), h_max * FT_PER_M, 1e-5) or
            h_max is not None and _close(_num(program.value(x)), h_max / 0.3048, 1e-9)]
    # a US-units table's heights in feet, the apogee cell reading a metres copy of them
    metres = [x for x in over_helpers if h_max is not None and
              _close(_num(program.value(x)), h_max * 0.3048) and _labelled(program, x, "apogee")]
    out["apogee"] = _pick(program, direct, "apogee", table) or \
        _pick(program, metres, "apogee", table, need_label=True) or \
        _pick(program, [x for x in cand_h if _labelled(program, x, "apogee") and x not in feet],
              "apogee", table, need_label=True) or \
        _pick(program, [x for x in feet if _labelled(program, x, "apogee") and
                        not normalise(label_of(program, x))[1] == "ft"], "apogee", table,
              need_label=True) or \
        _pick(program, [x for x in over_helpers if x not in feet
                        and x not in helpers and _labelled(program, x, "apogee")],
              "apogee", table, need_label=True)      # over a helper column, its value off
    if feet:
        out["apogee_ft"] = _pick(program, [x for x in feet if x != out.get("apogee")],
                                 "apogee", table)
    ap = out.get("apogee")
    if out.get("apogee_ft") is None and ap is not None:
        # a wrong feet line (metres divided by 3.28084) holds no value to find it by: its
        # label (the apogee, in feet) and what it reads, the apogee or the height column
        pool = [x for x in sorted(set(cand_h) | set(program.readers([ap])))
                if x != ap and x not in mine and _in_feet(program, x)]
        if pool:
            out["apogee_ft"] = pool[0]
    t_top = values["time"][top] if top is not None and top < len(values["time"]) else None
    # the row of the apogee times Δt (MATCH(apogee, heights, 0)*Δt) reads no time cell: a
    # cell that reads the height column or the apogee cell is a candidate too
    cand_t = sorted(readers["time"] | {x for x in readers["height"] if x != ap} |
                    (program.readers([ap], outside) if ap else set()))
    # a cell of a filled-down column (a copy of the time column on another sheet, an apex
    # flag) holds one row's time, not the apogee's
    cand_t = [x for x in cand_t if not _in_run(program, x)]
    out["apogee_time"] = _pick(program, [x for x in cand_t if _close(
        _num(program.value(x)), t_top) or t_top is not None and
        _close(_num(program.value(x)), t_top * 1000.0)], "apogee_time", table) or \
        _pick(program, [x for x in cand_t if _labelled(program, x, "apogee_time") and
                        (ap is None or ap in program.reads(x) or readers["height"] & {x})],
              "apogee_time", table, need_label=True)
    for key, col in (("max_speed", "speed"), ("max_acc", "acc")):
        vs = [v for v in values[col] if v is not None]
        top_v = max(vs) if vs else None
        cand = sorted(readers[col])
        out[key] = _pick(program, [x for x in cand if _close(_num(program.value(x)), top_v)],
                         key, table) or _pick(program, [x for x in cand if _labelled(
                             program, x, key)], key, table, need_label=True)
    for key in ("apogee", "apogee_time", "max_speed", "max_acc"):
        if out.get(key) is None:
            out[key] = _typed_result(program, table, key, mine)
    return {k: v for k, v in out.items() if v is not None}


def _in_run(program, x) -> bool:
    """Whether the cell above or below x holds a formula of x's own shape (a column run)."""
    key = program.shape_key(x)
    return key is not None and any(program.shape_key((x[0], x[1] + d, x[2])) == key
                                   for d in (-1, 1))


def _last_of_runs(program, cells) -> list:
    """``cells`` with each run of one formula shape down a column (a running maximum) cut to
    its last cell."""
    out = []
    for x in cells:
        below = (x[0], x[1] + 1, x[2])
        if below in cells and program.shape_key(below) == program.shape_key(x):
            continue
        out.append(x)
    return out


def _typed_result(program, table, key, mine):
    """A result typed in as a number where its formula belongs, by its label on the table's
    sheet, or a formula so labelled that reads no cell of the table (a Simplified result
    times a typed ratio): checked as a result (a typed one, since it does not move with the
    table's inputs)."""
    sd = program.wb.sheets[table.sheet]
    for (r, c), v in sorted(sd.constants.items()):
        x = (table.sheet, r, c)
        if isinstance(v, float) and x not in mine and _labelled(program, x, key) and \
                normalise(label_of(program, x))[1] != "ft":
            return x
    for r, c in sorted(program.cells.get(table.sheet, {})):
        x = (table.sheet, r, c)
        if x not in mine and program.is_formula(x) and is_num(program.value(x)) and \
                _labelled(program, x, key) and normalise(label_of(program, x))[1] != "ft" \
                and not program.precedents([x]) & mine:
            return x
    return None


def _pick(program, cells, key, table, need_label=False):
    """The best of several candidate cells: labelled as the result, on the table's sheet,
    first in reading order."""
    if not cells:
        return None
    ranked = sorted(cells, key=lambda x: (not _labelled(program, x, key), x[0] != table.sheet,
                                          x[1], x[2]))
    if need_label and not _labelled(program, ranked[0], key):
        return None
    return ranked[0]


__all__ = ["find_results", "vocabulary"]
