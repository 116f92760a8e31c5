"""The values of a built workbook's formulas, computed without the ``formulas`` package.

The builder writes a small, known subset of Excel's formula language (cell and range
references, optionally on another sheet; numbers, text; ``+ - * / ^ & = <> < <= > >=``, unary
minus, ``%``; function calls). :func:`parse` reads that subset into the plain trees of the fast
engine (:mod:`rocketsheet.fastcalc`), whose compiler and Excel semantics then compute every
cell, so the values cached in the file are the fast engine's. A defined name the builder wrote
(a cell or a range, e.g. ``CurveThrust``) reads as its reference. Anything outside the subset
(another name, an array, an unknown function) is a bug in the builder and raises
:class:`FormulaSubsetError`.

Cells that share a relative (R1C1) shape share one compiled closure, as in the fast engine.
"""

from __future__ import annotations

import re

from .. import fastcalc
from ..refs import cell_ref, col_index


class FormulaSubsetError(ValueError):
    """A formula outside the subset the builder writes (a bug in the builder)."""


_TOKEN = re.compile(r"""
    (?P<ws>\s+)
  | (?P<str>"(?:[^"]|"")*")
  | (?P<ref>(?:(?P<sheet>'(?:[^']|'')+'|[A-Za-z_][A-Za-z0-9_.]*)!)?
        (?P<a>\$?[A-Z]{1,3}\$?[0-9]{1,7})(?::(?P<b>\$?[A-Z]{1,3}\$?[0-9]{1,7}))?
        (?![A-Za-z0-9_(!]))
  | (?P<num>(?:[0-9]+(?:\.[0-9]*)?|\.[0-9]+)(?:[Ee][+-]?[0-9]+)?)
  | (?P<fn>[A-Za-z_][A-Za-z0-9_.]*)\(
  | (?P<bool>TRUE|FALSE)(?![A-Za-z0-9_(])
  | (?P<name>[A-Za-z_][A-Za-z0-9_.]*)(?![A-Za-z0-9_.(!])
  | (?P<err>\#(?:DIV/0!|VALUE!|REF!|NAME\?|NUM!|N/A|NULL!))
  | (?P<op><>|<=|>=|[-+*/^&=<>%])
  | (?P<punct>[(),])
""", re.X)

_A1 = re.compile(r"(\$?)([A-Z]{1,3})(\$?)([0-9]+)")

#: Binary operators by precedence (Excel: comparison < & < + - < * / < ^).
_BINARY = {"=": 1, "<>": 1, "<": 1, "<=": 1, ">": 1, ">=": 1, "&": 2, "+": 3, "-": 3,
           "*": 4, "/": 4, "^": 5}


def _tokens(text: str) -> list[tuple[str, object]]:
    out = []
    pos = 0
    while pos < len(text):
        m = _TOKEN.match(text, pos)
        if m is None:
            raise FormulaSubsetError(f"cannot read {text[pos:pos + 20]!r} in ={text}")
        pos = m.end()
        kind = m.lastgroup if m.lastgroup not in ("sheet", "a", "b") else "ref"
        if m.group("ref"):
            kind = "ref"
        if kind == "ws":
            continue
        if kind == "ref":
            sheet = m.group("sheet")
            if sheet and sheet.startswith("'"):
                sheet = sheet[1:-1].replace("''", "'")
            out.append(("ref", (sheet, m.group("a"), m.group("b") or m.group("a"))))
        elif kind == "fn":
            out.append(("fn", m.group("fn").upper()))
        else:
            out.append((kind, m.group(kind)))
    out.append(("end", None))
    return out


def parse(formula: str, row: int, col: int, names: dict | None = None) -> tuple:
    """A formula (with or without its leading ``=``) as a tree in R1C1 form: a relative
    reference holds its offset from (row, col), an absolute one its address. The tree is the
    formula's shape: two cells share it exactly when one is the other copied. ``names`` maps
    an upper-case defined name to its (sheet, first cell, last cell)."""
    text = formula[1:] if formula.startswith("=") else formula
    toks = _tokens(text)
    i = 0

    def peek():
        return toks[i]

    def take(kind=None, value=None):
        nonlocal i
        t = toks[i]
        if (kind and t[0] != kind) or (value is not None and t[1] != value):
            raise FormulaSubsetError(f"unexpected {t[1]!r} in ={text}")
        i += 1
        return t

    def ref(sheet, a, b):
        out = []
        for addr in (a, b):
            ca, cl, rabs, rw = _A1.fullmatch(addr).groups()
            r, c = int(rw), col_index(cl)
            out.append((r if rabs else r - row, rabs == "$", c if ca else c - col, ca == "$"))
        (r1, ar1, c1, ac1), (r2, ar2, c2, ac2) = out
        return ("ref", sheet, r1, c1, r2, c2, (ar1, ac1, ar2, ac2))

    def atom():
        kind, v = take()
        if kind == "op" and v in ("-", "+"):
            return ("un", "u" + v, atom())
        if kind == "num":
            node = ("num", float(v))
        elif kind == "str":
            node = ("str", v[1:-1].replace('""', '"'))
        elif kind == "bool":
            node = ("bool", v == "TRUE")
        elif kind == "err":
            node = ("err", v)
        elif kind == "ref":
            node = ref(*v)
        elif kind == "name":
            target = (names or {}).get(v.upper())
            if target is None:
                raise FormulaSubsetError(f"unknown name {v!r} in ={text}")
            node = ref(*target)
        elif kind == "fn":
            args = []
            if peek() != ("punct", ")"):
                while True:
                    if peek() in (("punct", ","), ("punct", ")")):
                        args.append(("empty",))
                    else:
                        args.append(expr(0))
                    if peek() == ("punct", ","):
                        take()
                        continue
                    break
            take("punct", ")")
            node = ("fn", v, tuple(args))
        elif (kind, v) == ("punct", "("):
            node = expr(0)
            take("punct", ")")
        else:
            raise FormulaSubsetError(f"unexpected {v!r} in ={text}")
        while peek() == ("op", "%"):
            take()
            node = ("un", "%", node)
        return node

    def expr(min_prec):
        left = atom()
        while True:
            kind, v = peek()
            prec = _BINARY.get(v) if kind == "op" else None
            if prec is None or prec < min_prec:
                return left
            take()
            left = ("op", v, left, expr(prec + 1))

    tree = expr(0)
    if peek()[0] != "end":
        raise FormulaSubsetError(f"unexpected {peek()[1]!r} in ={text}")
    return tree


def _absolute(tree, row: int, col: int):
    """The shape's tree for the cell at (row, col): addresses instead of offsets."""
    def leaf(n):
        if n[0] != "ref":
            return n
        _, sh, r1, c1, r2, c2, (ar1, ac1, ar2, ac2) = n
        return ("ref", sh, r1 if ar1 else r1 + row, c1 if ac1 else c1 + col,
                r2 if ar2 else r2 + row, c2 if ac2 else c2 + col, (ar1, ac1, ar2, ac2))
    return fastcalc.map_leaves(tree, leaf)


def _cell_name(sheet, r, c) -> str:
    return f"{sheet}!{cell_ref(r, c)}"


_NAME_REF = re.compile(r"(?:'((?:[^']|'')+)'|([A-Za-z_][A-Za-z0-9_.]*))!"
                       r"(\$[A-Z]{1,3}\$[0-9]{1,7})(?::(\$[A-Z]{1,3}\$[0-9]{1,7}))?")


def defined_names(wb) -> dict[str, tuple]:
    """The workbook's defined names that are one absolute cell or range on a sheet:
    upper-case name -> (sheet, first cell, last cell)."""
    out = {}
    for name, dn in wb.defined_names.items():
        m = _NAME_REF.fullmatch((dn.attr_text or "").strip())
        if m:
            sheet = m.group(1).replace("''", "'") if m.group(1) else m.group(2)
            out[name.upper()] = (sheet, m.group(3), m.group(4) or m.group(3))
    return out


def compute(constants: dict[str, dict], formulas: dict[str, dict],
            names: dict | None = None) -> dict[str, dict]:
    """Every formula cell's value: ``{sheet: {(row, col): value}}``.

    ``constants`` maps each sheet to ``{(row, col): number or text}``; ``formulas`` to
    ``{(row, col): "=..."}``. Values are floats, text, booleans or :class:`fastcalc.XlErr`,
    as the fast engine computes them; ``names`` as :func:`parse` takes them.
    """
    book = fastcalc.Book(constants, formulas)
    compiled: dict = {}
    cells: dict = {}
    for title, fs in formulas.items():
        mine = cells.setdefault(title, {})
        for (r, c), text in fs.items():
            shape = parse(text, r, c, names)
            entry = compiled.get((title, shape))
            if entry is None:
                try:
                    fn = fastcalc.compile_tree(_absolute(shape, r, c), book, title)
                except fastcalc.Unsupported as e:
                    raise FormulaSubsetError(f"{_cell_name(title, r, c)}: {e}") from None
                entry = compiled[(title, shape)] = (fn, r, c)
            fn, r0, c0 = entry
            mine[(r, c)] = (fn, r - r0, c - c0)
    values = fastcalc.evaluate_on_demand(book, cells, _cell_name)
    return {title: {key: values[title][key] for key in fs} for title, fs in formulas.items()}


def workbook_values(wb) -> dict[str, dict]:
    """The values of every formula cell of an openpyxl workbook as the builder made it."""
    constants: dict[str, dict] = {}
    formulas: dict[str, dict] = {}
    for ws in wb.worksheets:
        cs, fs = {}, {}
        for (r, c), cell in ws._cells.items():
            v = cell.value
            if v is None:
                continue
            if isinstance(v, str) and v.startswith("=") and cell.data_type == "f":
                fs[(r, c)] = v
            elif isinstance(v, bool) or isinstance(v, str):
                cs[(r, c)] = v
            elif isinstance(v, (int, float)):
                cs[(r, c)] = float(v)
            else:
                raise FormulaSubsetError(f"{_cell_name(ws.title, r, c)}: a {type(v).__name__}")
        constants[ws.title] = cs
        formulas[ws.title] = fs
    return compute(constants, formulas, defined_names(wb))
