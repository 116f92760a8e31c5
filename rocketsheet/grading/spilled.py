"""Excel 365 dynamic arrays read cell by cell, for grading.

A time column ``=SEQUENCE(161,1,0,Deltat)`` in E2, a thrust column
``=IFS(E2#<=BurnTime,Thrust,TRUE,0)`` in F2: each anchor computes a whole column, and its other
cells hold values but no formula. The grader reads a table row by row (what each row's cells
compute from the row before), so each such anchor is rewritten as the formulas its cells would
hold had the column been filled down: element k of ``SEQUENCE(n,1,start,step)`` is
``start+step*k``, ``E2#`` is E2's cell of the same row, a range as tall as the spill taken
element by element (``L2:L162/0.3048``) is its cell of the row. An anchor whose formula is not
element by element (SORT, FILTER, an aggregate of the spill, LET) stays a dynamic array.

The rewritten workbook is used only when it evaluates to the file's own values, cell for cell
(the engine's evaluation of the original); otherwise the original is graded as it is.
"""

from __future__ import annotations

import dataclasses

from ..engine.address import cell_name, col_letter
from ..engine.core import evaluate_fast
from ..engine.parse import parse, rebuild
from ..engine.values import XlErr
from ..errors import ControlFlow, FormulaError, NotElementwise, RocketsheetError

#: Functions whose arguments are taken element by element over an array (a range as tall as
#: the spill in one of them is that row's cell).
ELEMENTWISE = frozenset({"IF", "IFS", "IFERROR", "ABS", "EXP", "LN", "LOG10", "SQRT", "SIGN",
                         "ROUND", "ROUNDUP", "ROUNDDOWN", "INT", "SIN", "COS", "TAN", "PI",
                         "POWER", "NOT", "ISNUMBER", "ISBLANK", "N", "VALUE", "TEXTBEFORE",
                         "TEXTAFTER", "LEFT", "RIGHT", "MID", "TRIM", "SUBSTITUTE", "LEN",
                         "REPLACE", "UPPER", "LOWER", "ISTEXT", "ISERROR", "ISERR", "ISNA",
                         "IFNA", "TEXT", "FIND", "SEARCH", "EXACT", "NUMBERVALUE", "DEGREES",
                         "RADIANS", "ATAN", "ASIN", "ACOS", "SINH", "COSH", "TANH", "MOD",
                         "TRUNC"})
#: Functions Excel writes with the _xlfn. prefix (the rewritten text keeps it).
FUTURE = frozenset({"IFS", "XLOOKUP", "XMATCH", "SEQUENCE", "SWITCH", "MAXIFS", "MINIFS",
                    "CONCAT", "TEXTJOIN", "STDEV.S", "STDEV.P", "VAR.S", "VAR.P", "IFNA",
                    "ANCHORARRAY", "LET", "SORT", "FILTER", "UNIQUE", "TEXTBEFORE",
                    "TEXTAFTER", "SCAN", "LAMBDA"})


def cell_by_cell(wb, ev):
    """(wb, ev) with each element-by-element dynamic array written as one formula per cell,
    and a note saying so; the inputs themselves when there is none, or when the rewritten
    workbook does not evaluate to the same values."""
    spills = getattr(ev, "spills", None) or {}
    if not spills:
        return wb, ev
    sheets = dict(wb.sheets)
    done = []
    moved: dict = {}             # (sheet, row, col) of a converted anchor -> its spill
    for title, ranges in spills.items():
        sd = sheets.get(title)
        if sd is None:
            continue
        formulas = dict(sd.formulas)
        anchors = dict(getattr(sd, "dynamic_arrays", None) or {})
        converted = False
        for (ar, ac), (r1, c1, r2, c2) in sorted(ranges.items()):
            text = formulas.get((ar, ac))
            if text is None or (r1, c1) == (r2, c2):
                continue                # a one-cell array (an XLOOKUP's answer) is its value
            try:
                tree = parse(text)
                cells = {(r, c): "=" + _text(_cell_tree(tree, r - ar, c - ac, r2 - r1 + 1,
                                                        c2 - c1 + 1, (ar, ac)), title)
                         for r in range(r1, r2 + 1) for c in range(c1, c2 + 1)}
            except (NotElementwise, FormulaError, ValueError, TypeError, IndexError):
                continue
            if any(k in formulas and k != (ar, ac) for k in cells):
                continue
            formulas.update(cells)
            anchors.pop((ar, ac), None)
            moved[(title.upper(), ar, ac)] = (r1, c1, r2, c2)
            converted = True
            done.append(f"{cell_name(title, ar, ac)} ({cell_name(title, r1, c1)}:"
                        f"{col_letter(c2)}{r2})")
        if converted:
            sheets[title] = dataclasses.replace(sd, formulas=formulas, dynamic_arrays=anchors)
    if not done:
        return wb, ev
    for title, sd in list(sheets.items()):      # E2# elsewhere: the range it spilled over
        rewritten = {}
        for key, text in sd.formulas.items():
            if "ANCHORARRAY" not in text.upper():
                continue
            try:
                new = _spill_ranges(parse(text), title, moved)
            except (FormulaError, ValueError, TypeError):
                continue
            if new is not None:
                rewritten[key] = "=" + _text(new, title)
        if rewritten:
            sheets[title] = dataclasses.replace(sd, formulas={**sd.formulas, **rewritten})
    wb2 = dataclasses.replace(wb, sheets=sheets)
    try:
        ev2 = evaluate_fast(wb2, fallback=True)
    except (RocketsheetError, ControlFlow, RecursionError):   # the original, as it is
        return wb, ev
    if not _same_values(ev, ev2):
        return wb, ev
    ev2.notes = list(getattr(ev, "notes", []))
    ev2.notes.append("dynamic arrays read cell by cell, as if filled down: " +
                     ", ".join(done))
    return wb2, ev2


def _same_values(a, b) -> bool:
    for title, vals in a.values.items():
        other = b.values.get(title, {})
        for k, v in vals.items():
            w = other.get(k)
            if type(v) is XlErr or type(w) is XlErr:
                # an error either way (a function the engine lacks gives #NAME? in one and
                # another code in the other) is no number the rewrite changed
                if not (type(v) is XlErr and type(w) is XlErr):
                    return False
            elif v != w and not (v != v and w != w):
                return False
    return True


def _spill_ranges(n, sheet, moved):
    """The tree with each ANCHORARRAY of a converted anchor replaced by its spill range;
    None when it has none."""
    hit = [False]

    def walk(x):
        k = x[0]
        if k == "fn":
            if x[1] == "ANCHORARRAY" and x[2] and x[2][0][0] == "ref":
                _, sh, r, c, _, _, flags = x[2][0]
                span = moved.get(((sh or sheet).upper(), r, c))
                if span is not None:
                    hit[0] = True
                    r1, c1, r2, c2 = span
                    return ("ref", sh, r1, c1, r2, c2, (flags[0], flags[1]) * 2)
        if k == "unsupported":
            raise ValueError(x[1])
        return rebuild(x, walk)
    out = walk(n)
    return out if hit[0] else None


def _cell_tree(n, i, j, h, w, anchor):
    """The tree of element (i, j) of the dynamic array anchored at ``anchor`` (row, column),
    h x w, whose formula is n. A running SCAN(init, array, LAMBDA(acc, x, body)) down a
    column or along a row is its body with acc the element before (init for the first) and
    x the array's element: I20 = I19 + H20*dt. Google's ARRAYFORMULA(x) is x."""
    while n[0] == "fn" and n[1] == "ARRAYFORMULA" and len(n[2]) == 1:
        n = n[2][0]
    if n[0] == "fn" and n[1] == "SCAN" and len(n[2]) == 3 and n[2][2][0] == "fn" and \
            n[2][2][1] == "LAMBDA" and len(n[2][2][2]) == 3 and n[2][0] != ("empty",):
        init, array, (_, _, (acc, x, body)) = n[2]
        if (h != 1 and w != 1) or acc[0] != "name" or x[0] != "name":
            raise NotElementwise
        first = (i if w == 1 else j) == 0
        r, c = anchor[0] + i - (w == 1), anchor[1] + j - (w != 1)
        before = init if first else ("ref", None, r, c, r, c, (False,) * 4)
        put = {acc[1]: before, x[1]: _element(array, i, j, h, w, True)}

        def walk(t):
            if t[0] == "name" and t[2] is None and t[1] in put:
                return put[t[1]]
            if t[0] == "fn" and t[1] in ("LET", "LAMBDA"):
                raise NotElementwise        # a name of its own may hide the parameters
            return rebuild(t, walk)
        return walk(body)
    return _element(n, i, j, h, w, True)


def _element(n, i, j, h, w, elementwise):
    """The tree of element (i, j) of a dynamic array of h x w whose anchor formula is n."""
    k = n[0]
    if k == "fn":
        name, args = n[1], n[2]
        if name == "ANCHORARRAY":
            ref = args[0]
            if ref[0] != "ref":
                raise NotElementwise
            _, sh, r1, c1, _, _, flags = ref
            return ("ref", sh, r1 + i, c1 + j, r1 + i, c1 + j, flags)
        if name == "SEQUENCE" and elementwise:
            vals = list(args) + [None] * (4 - len(args))
            cols = vals[1]
            n_cols = 1.0 if cols is None or cols == ("empty",) else \
                cols[1] if cols[0] == "num" else None
            if n_cols is None:
                raise NotElementwise
            start = ("num", 1.0) if vals[2] in (None, ("empty",)) else vals[2]
            step = ("num", 1.0) if vals[3] in (None, ("empty",)) else vals[3]
            return ("op", "+", start, ("op", "*", step, ("num", float(i * int(n_cols) + j))))
        if name in (":", " ", ","):
            if elementwise:
                raise NotElementwise
            return n
        inner = elementwise and name in ELEMENTWISE
        if name in ("LET", "SORT", "FILTER", "UNIQUE", "TRANSPOSE", "INDIRECT", "OFFSET"):
            raise NotElementwise
        return ("fn", name, tuple(_element(a, i, j, h, w, inner) for a in args))
    if k == "ref":
        _, sh, r1, c1, r2, c2, flags = n
        if (r1, c1) == (r2, c2):
            return n
        if elementwise and (r2 - r1 + 1, c2 - c1 + 1) == (h, w):
            return ("ref", sh, r1 + i, c1 + j, r1 + i, c1 + j, (False, False, False, False))
        if elementwise:
            raise NotElementwise
        return n
    if k in ("op", "chain", "un"):
        return rebuild(n, lambda x: _element(x, i, j, h, w, elementwise))
    if k in ("num", "str", "bool", "err", "empty", "name"):
        return n
    raise NotElementwise


def _text(n, sheet) -> str:
    """A tree as formula text (without the "="), every operation in parentheses."""
    k = n[0]
    if k == "num":
        x = n[1]
        return repr(int(x)) if x.is_integer() and abs(x) < 1e15 else repr(x)
    if k == "str":
        return '"' + n[1].replace('"', '""') + '"'
    if k == "bool":
        return "TRUE" if n[1] else "FALSE"
    if k == "err":
        return n[1]
    if k == "empty":
        return ""
    if k == "name":
        return n[1] if not n[2] else "'" + n[2].replace("'", "''") + "'!" + n[1]
    if k == "ref":
        _, sh, r1, c1, r2, c2, (a1, b1, a2, b2) = n
        one = f"{'$' if b1 else ''}{col_letter(c1)}{'$' if a1 else ''}{r1}"
        two = f"{'$' if b2 else ''}{col_letter(c2)}{'$' if a2 else ''}{r2}"
        ref = one if (r1, c1) == (r2, c2) else f"{one}:{two}"
        if sh and sh != sheet:
            ref = "'" + sh.replace("'", "''") + "'!" + ref
        return ref
    if k == "op":
        return f"({_text(n[2], sheet)}{n[1]}{_text(n[3], sheet)})"
    if k == "chain":
        out = _text(n[2][0], sheet)
        for sym, x in zip(n[1], n[2][1:]):
            out += sym + _text(x, sheet)
        return f"({out})"
    if k == "un":
        inner = _text(n[2], sheet)
        return f"({inner})%" if n[1] == "%" else ("-" if n[1] == "u-" else "+") + f"({inner})"
    if k == "fn":
        name = n[1]
        prefix = "_xlfn." if name in FUTURE else ""
        return f"{prefix}{name}({','.join(_text(a, sheet) for a in n[2])})"
    raise ValueError(k)
