"""Formula text to a plain tree: the fast engine's parser.

A small Pratt parser of Excel's grammar (the reference engine's own parser, in ``formulas``,
is reached only through :mod:`rocketsheet.engine.formulas_adapter`). It reads every construct
a workbook holds (scientific literals, whole-column and reversed ranges, sheet-qualified and
quoted references, ``_xlfn.`` names, empty arguments, ``--x``, the reference operators
``:``, space (intersection) and ``,`` inside parentheses (union), as ``("fn", ":" | " " |
",", operands)``) and marks what it does not compile (structured references, array
constants, 3-D references) as ``("unsupported", why)``, so those shapes go to the reference
engine.

Tree nodes: ``("num", x)`` ``("str", s)`` ``("bool", b)`` ``("err", code)`` ``("empty",)``
``("ref", sheet|None, r1, c1, r2, c2, (r1abs, c1abs, r2abs, c2abs))`` ``("name", NAME, sheet)``
``("external", text)`` ``("op", sym, a, b)`` ``("chain", syms, operands)`` (a run of one
precedence level, left to right) ``("un", "u-"|"u+"|"%", a)`` ``("fn", NAME, args)``
``("unsupported", why)``.

Excel's limits are checked here: 8 192 characters, 64 levels of nested functions, and (ours)
128 levels of parentheses. A long run of operators (an 8 000-character ``1+1+...``) is one
flat node, not a deep tree.
"""

from __future__ import annotations

import functools
import re

from ..errors import FormulaError, FormulaLimit, Unsupported
from .address import COLUMN, QUOTED_SHEET, ROW, col_index, unquote_sheet
from .functions.registry import canonical_name
from .values import MAX_COL, MAX_ROW

MAX_FORMULA_CHARS = 8192
MAX_FUNCTION_NESTING = 64
MAX_DEPTH = 128


_TOKEN = re.compile(rf"""
  (?P<ws>\s+)
| (?P<str>"(?:[^"]|"")*")
| (?P<rows>\$?{ROW}:\$?{ROW})(?![A-Za-z0-9_.(\[])
| (?P<num>(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?)
| (?P<err>\#(?:DIV/0!|N/A|NAME\?|NULL!|NUM!|REF!|VALUE!|GETTING_DATA|SPILL!|CALC!))
| (?P<ref>(?:(?P<sheet>{QUOTED_SHEET}|[\w.\\\[\]]+(?::[\w.]+)?)!)?
      (?P<body>\$?{COLUMN}\$?{ROW}(?::\$?{COLUMN}\$?{ROW})?(?![A-Za-z0-9_.(\[])
       |\$?{COLUMN}:\$?{COLUMN}(?![A-Za-z0-9_.(\[])
       |\$?{ROW}:\$?{ROW}(?![A-Za-z0-9_.(\[])
       |[^\W\d][\w.\\?]*
       |\\[\w.\\?]*
       |\#REF!))
| (?P<op><=|>=|<>|[-+*/^&%=<>:(),;{{}}|@\[\]!])
""", re.X)

#: An error literal, which a "#" after a reference does not start (E2# is a spill range).
_ERROR_AT = re.compile(r"\#(?:DIV/0!|N/A|NAME\?|NULL!|NUM!|REF!|VALUE!|GETTING_DATA|SPILL!|CALC!)")
_CELL = re.compile(rf"(\$?)({COLUMN})(\$?)({ROW})$")
_COLS = re.compile(rf"(\$?)({COLUMN}):(\$?)({COLUMN})$")
_ROWS = re.compile(rf"(\$?)({ROW}):(\$?)({ROW})$")

BINARY_POWER = {"=": 1, "<>": 1, "<": 1, "<=": 1, ">": 1, ">=": 1, "&": 2, "+": 3, "-": 3,
                "*": 4, "/": 4, "^": 5}
PREFIX_POWER = 6


def _sheet_name(raw: str | None):
    return None if raw is None else unquote_sheet(raw)


def _reference(sheet_raw, body):
    """A reference token as a tree leaf."""
    sheet = _sheet_name(sheet_raw)
    if sheet is not None and ("[" in sheet or "]" in sheet):
        return ("external", (sheet_raw or "") + "!" + body)
    if sheet is not None and ":" in sheet and not sheet_raw.startswith("'"):
        return ("unsupported", "a 3-D reference")
    if body.upper() == "#REF!":
        return ("err", "#REF!")
    a, _, b = body.partition(":")
    m1 = _CELL.match(a)
    if m1 and (not b or _CELL.match(b)):
        m2 = _CELL.match(b) if b else m1
        r1, c1 = int(m1.group(4)), col_index(m1.group(2))
        r2, c2 = int(m2.group(4)), col_index(m2.group(2))
        if max(c1, c2) <= MAX_COL and max(r1, r2) <= MAX_ROW and min(r1, r2) >= 1:
            flags = (m1.group(3) == "$", m1.group(1) == "$", m2.group(3) == "$",
                     m2.group(1) == "$")
            return ("ref", sheet, r1, c1, r2, c2, flags)
        if b:
            return ("err", "#REF!")
    m = _COLS.match(body)
    if m:
        c1, c2 = col_index(m.group(2)), col_index(m.group(4))
        return ("ref", sheet, 1, c1, MAX_ROW, c2, (True, m.group(1) == "$", True,
                                                    m.group(3) == "$"))
    m = _ROWS.match(body)
    if m:
        r1, r2 = int(m.group(2)), int(m.group(4))
        if min(r1, r2) < 1 or max(r1, r2) > MAX_ROW:
            return ("err", "#REF!")
        return ("ref", sheet, r1, 1, r2, MAX_COL, (m.group(1) == "$", True, m.group(3) == "$",
                                                    True))
    return ("name", body.upper(), sheet)


def tokens(text: str):
    """(kind, value, extra) tokens of formula text (without the leading "=")."""
    out = []
    pos, n = 0, len(text)
    match = _TOKEN.match
    while pos < n:
        m = match(text, pos)
        if m is None:
            raise FormulaError(f"not a valid formula: unexpected {text[pos:pos + 10]!r}")
        kind = m.lastgroup
        if kind in ("sheet", "body"):
            kind = "ref"
        pos = m.end()
        if kind == "rows":
            out.append(("leaf", _reference(None, m.group("rows")), None))
            continue
        if kind == "ws":
            out.append(("ws", None, None))
        elif kind == "str":
            out.append(("str", m.group("str")[1:-1].replace('""', '"'), None))
        elif kind == "num":
            out.append(("num", float(m.group("num")), None))
        elif kind == "err":
            out.append(("err", m.group("err").upper(), None))
        elif kind == "ref":
            body = m.group("body")
            after = text[pos:pos + 1]
            if after == "(" and m.group("sheet") is None and not body.startswith("$"):
                out.append(("func", body, None))
            elif after == "[" and m.group("sheet") is None:
                out.append(("unsupported", "a structured reference", None))
                depth = 0
                while pos < n:           # skip Table1[[#This Row],[Col]]
                    ch = text[pos]
                    depth += ch == "["
                    depth -= ch == "]"
                    pos += 1
                    if depth == 0:
                        break
            elif m.group("sheet") is None and body.upper() in ("TRUE", "FALSE"):
                out.append(("bool", body.upper() == "TRUE", None))
            else:
                leaf = _reference(m.group("sheet"), body)
                if text.startswith("#", pos) and leaf[0] == "ref" and \
                        not _ERROR_AT.match(text, pos):
                    pos += 1            # E2#: the spill of E2's dynamic array, as Excel stores it
                    leaf = ("fn", "ANCHORARRAY", (leaf,))
                out.append(("leaf", leaf, None))
        else:
            out.append(("op", m.group("op"), None))
    return out


class _Parser:
    def __init__(self, toks):
        self.toks = [t for t in toks]
        self.i = 0
        self.depth = 0
        self.fdepth = 0

    def peek(self, skip_ws=True):
        i = self.i
        while skip_ws and i < len(self.toks) and self.toks[i][0] == "ws":
            i += 1
        return self.toks[i] if i < len(self.toks) else ("end", None, None)

    def next(self):
        while self.i < len(self.toks) and self.toks[self.i][0] == "ws":
            self.i += 1
        t = self.toks[self.i] if self.i < len(self.toks) else ("end", None, None)
        self.i += 1
        return t

    def expect(self, op):
        t = self.next()
        if t[0] != "op" or t[1] != op:
            raise FormulaError(f"not a valid formula: expected {op!r}")

    def _enter(self, function: bool):
        self.depth += 1
        if function:
            self.fdepth += 1
        if self.fdepth > MAX_FUNCTION_NESTING:
            raise FormulaLimit(f"nested too deeply (more than {MAX_FUNCTION_NESTING} levels "
                               "of nested functions; Excel allows 64)")
        if self.depth > MAX_DEPTH:
            raise FormulaLimit(f"nested too deeply (more than {MAX_DEPTH} levels of "
                               "parentheses)")

    def _leave(self, function: bool):
        self.depth -= 1
        if function:
            self.fdepth -= 1

    def expression(self, min_power=0):
        lhs = self.prefix()
        level, items, ops = None, [lhs], []
        while True:
            t = self.peek()
            if t[0] == "op" and t[1] == "%":
                self.next()
                items[-1] = ("un", "%", items[-1])
                continue
            if t[0] == "op" and t[1] == ":":
                self.next()
                rhs = self.prefix(range_operand=True)
                items[-1] = ("fn", ":", (items[-1], rhs))
                continue
            if t[0] == "op" and t[1] == " ":      # intersection: after ":", before the rest
                self.next()
                rhs = self.prefix(range_operand=True)
                while self.peek()[0] == "op" and self.peek()[1] == ":":
                    self.next()
                    rhs = ("fn", ":", (rhs, self.prefix(range_operand=True)))
                items[-1] = ("fn", " ", (items[-1], rhs))
                continue
            if t[0] != "op" or t[1] not in BINARY_POWER:
                break
            power = BINARY_POWER[t[1]]
            if power < min_power:
                break
            self.next()
            rhs = self.expression(power + 1)
            if level is None or power == level:
                level = power
                items.append(rhs)
                ops.append(t[1])
            else:                            # a lower level: fold what we have first
                items = [self._fold(items, ops), rhs]
                ops = [t[1]]
                level = power
        return self._fold(items, ops)

    @staticmethod
    def _fold(items, ops):
        if not ops:
            return items[0]
        if len(ops) == 1:
            return ("op", ops[0], items[0], items[1])
        return ("chain", tuple(ops), tuple(items))

    def prefix(self, range_operand=False):
        t = self.next()
        kind, v, _ = t
        if kind == "op" and v in ("-", "+"):
            operand = self.expression(PREFIX_POWER)
            return ("un", "u-" if v == "-" else "u+", operand)
        if kind == "op" and v == "(":
            self._enter(False)
            inner = self.expression()
            if self.peek()[0] == "op" and self.peek()[1] == ",":      # (A1:B2,C3): a union
                parts = [inner]
                while self.peek()[0] == "op" and self.peek()[1] == ",":
                    self.next()
                    parts.append(self.expression())
                inner = ("fn", ",", tuple(parts))
            self.expect(")")
            self._leave(False)
            return inner
        if kind == "op" and v == "{":
            return self.array_constant()
        if kind == "op" and v == "@":
            return self.prefix()             # implicit intersection: our default anyway
        if kind == "num":
            return ("num", v)
        if kind == "str":
            return ("str", v)
        if kind == "bool":
            return ("bool", v)
        if kind == "err":
            return ("err", v)
        if kind == "leaf":
            return v
        if kind == "unsupported":
            raise Unsupported(v)
        if kind == "func":
            return self.call(v)
        raise FormulaError("not a valid formula: unexpected "
                           f"{'end' if kind == 'end' else repr(v)}")

    def array_constant(self):
        """``{1,2,3;4,5,6}`` after its brace: ("arr", rows), each row a tuple of numbers, text,
        TRUE/FALSE and errors (XlErr), as Excel allows them (a sign only before a number;
        every row as long as the first)."""
        from .values import XlErr
        rows, row = [], []
        while True:
            t = self.next()
            sign = None
            if t[0] == "op" and t[1] in ("-", "+"):
                sign, t = t[1], self.next()
            if t[0] == "num":
                row.append(-t[1] if sign == "-" else t[1])
            elif sign is None and t[0] in ("str", "bool"):
                row.append(t[1])
            elif sign is None and t[0] == "err":
                row.append(XlErr(t[1]))
            else:
                raise FormulaError("not a valid formula: an array constant holds numbers, "
                                   "text, TRUE/FALSE and errors only")
            t = self.next()
            if t[0] == "op" and t[1] in (";", "}"):
                rows.append(tuple(row))
                row = []
                if t[1] == "}":
                    break
            elif not (t[0] == "op" and t[1] == ","):
                raise FormulaError("not a valid formula: an array constant that does not end")
        if len({len(r) for r in rows}) != 1:
            raise FormulaError("not a valid formula: an array constant's rows differ in length")
        return ("arr", tuple(rows))

    def call(self, name):
        self.expect("(")
        self._enter(True)
        args = []
        if self.peek()[0] == "op" and self.peek()[1] == ")":
            self.next()
        else:
            while True:
                t = self.peek()
                if t[0] == "op" and t[1] in (",", ")"):
                    args.append(("empty",))
                else:
                    args.append(self.expression())
                t = self.next()
                if t[0] == "op" and t[1] == ",":
                    continue
                if t[0] == "op" and t[1] == ")":
                    break
                raise FormulaError("not a valid formula: expected ',' or ')' in "
                                   f"{name}()")
        self._leave(True)
        return ("fn", canonical_name(name), tuple(args))


def _ends_operand(t) -> bool:
    return t[0] in ("leaf", "unsupported") or (t[0] == "op" and t[1] == ")")


def _starts_operand(t) -> bool:
    return t[0] in ("leaf", "func", "unsupported") or (t[0] == "op" and t[1] == "(")


def _intersections(toks) -> list:
    """The tokens without whitespace, except Excel's intersection operator: a space between
    the end of one operand (a reference, a name, a closing parenthesis) and the start of the
    next (a reference, a function, an opening parenthesis), as in ``SUM(B2:E5 C3:D4)`` and
    ``COLUMNS((G15:H16) H14:H23)``; it becomes the operator token ``" "``."""
    out = []
    pending = False
    for t in toks:
        if t[0] == "ws":
            pending = bool(out)
            continue
        if pending and _ends_operand(out[-1]) and _starts_operand(t) and (
                out[-1][0] != "op" or t[0] != "func"):
            out.append(("op", " ", None))
        pending = False
        out.append(t)
    return out


def _strings_removed(text: str) -> str:
    return re.sub(r'"(?:[^"]|"")*"', '""', text)


@functools.lru_cache(maxsize=8192)
def parse(formula: str):
    """A formula (``"=..."``) as a tree. Raises FormulaError for invalid text or a formula
    past Excel's limits; a construct the fast engine does not compile is a node
    ``("unsupported", why)`` (the whole tree, when it is the parser that cannot go on)."""
    if len(formula) > MAX_FORMULA_CHARS:
        raise FormulaLimit(f"longer than Excel allows ({len(formula)} > {MAX_FORMULA_CHARS} "
                           "characters)")
    text = formula[1:] if formula.startswith("=") else formula
    bare = _strings_removed(text)
    if "|" in bare:
        return ("outside", "DDE " + text[:80])         # =App|Topic!Item: a DDE link
    p = _Parser(_intersections(tokens(text)))
    try:
        tree = p.expression()
    except Unsupported as e:
        return ("unsupported", str(e))
    except RecursionError:
        raise FormulaLimit("nested too deeply") from None
    if p.peek()[0] != "end":
        t = p.peek()
        if t[0] == "op" and t[1] == ",":
            return ("unsupported", "a union of references")
        raise FormulaError(f"not a valid formula: unexpected {t[1]!r}")
    return tree


def children(n) -> tuple:
    """The operands of an operator node, the arguments of a function; () for a leaf."""
    k = n[0]
    if k == "op":
        return (n[2], n[3])
    if k in ("chain", "fn"):
        return n[2]
    if k == "un":
        return (n[2],)
    return ()


def functions(n, out=None) -> set:
    """The names of the functions ``n`` calls (the last part of a dotted name)."""
    if out is None:
        out = set()
    if n[0] == "fn":
        out.add(n[1].split(".")[-1])
    for x in children(n):
        functions(x, out)
    return out


def rebuild(n, f):
    """The node with ``f`` applied to each of its children (a leaf as it is)."""
    k = n[0]
    if k == "op":
        return ("op", n[1], f(n[2]), f(n[3]))
    if k in ("chain", "fn"):
        return (k, n[1], tuple(f(x) for x in n[2]))
    if k == "un":
        return ("un", n[1], f(n[2]))
    return n


def reference_text(text: str, a1: bool = True):
    """What INDIRECT's text names: ("ref", sheet, r1, c1, r2, c2), ("name", NAME, sheet),
    ("external", text) for another file, or None when it is no reference."""
    text = text.strip()
    if not a1:
        m = re.fullmatch(r"(?:('(?:[^']|'')+'|[^!]+)!)?[Rr](\d+)[Cc](\d+)", text)
        if not m:
            return ("external", text) if "[" in text else None
        r, c = int(m.group(2)), int(m.group(3))
        return ("ref", _sheet_name(m.group(1)), r, c, r, c)
    if "[" in _strings_removed(text):
        return ("external", text)
    try:
        toks = [t for t in tokens(text) if t[0] != "ws"]
    except FormulaError:
        return None
    if len(toks) != 1 or toks[0][0] != "leaf":
        return None
    leaf = toks[0][1]
    if leaf[0] == "ref":
        _, sh, r1, c1, r2, c2, _ = leaf
        return ("ref", sh, min(r1, r2), min(c1, c2), max(r1, r2), max(c1, c2))
    if leaf[0] in ("name", "external"):
        return leaf[:2] if leaf[0] == "external" else leaf
    return None
