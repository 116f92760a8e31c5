"""A small formula evaluator for the formulas this corpus writes (our own code, no
`formulas` package). It follows Excel/LibreOffice semantics where they matter here:

- operator precedence: unary minus binds tighter than ^ (-2^2 = 4), then %, ^, * /, + -, &,
  comparisons;
- numbers that agree to about 15 significant digits compare equal; a sum of two nearly
  opposite numbers is 0 (LibreOffice's approxAdd);
- aggregates skip text and empty cells inside ranges;
- dynamic arrays: a formula stored with t="array" over a range spills its array result;
  _xlfn.ANCHORARRAY(E2) is the spill range anchored at E2.

It evaluates an openpyxl Workbook loaded with formulas and returns {(sheet, row, col): value}.
"""
import math
import re
import sys

from openpyxl.utils import column_index_from_string, get_column_letter
from openpyxl.worksheet.formula import ArrayFormula


class XLError(Exception):
    def __init__(self, code):
        super().__init__(code)
        self.code = code

    def __repr__(self):
        return self.code


class Err:
    def __init__(self, code):
        self.code = code

    def __repr__(self):
        return self.code

    def __eq__(self, other):
        return isinstance(other, Err) and other.code == self.code


NA = "#N/A"
VALUE = "#VALUE!"
DIV0 = "#DIV/0!"
NAME = "#NAME?"
NUM = "#NUM!"
REF = "#REF!"


def approx_eq(a, b):
    if a == b:
        return True
    if math.isinf(a) or math.isinf(b):
        return False
    return abs(a - b) <= max(abs(a), abs(b)) * 2.0 ** -48 * 2


def approx_add(a, b):
    if ((a < 0 < b) or (b < 0 < a)) and approx_eq(a, -b):
        return 0.0
    return a + b


# ------------------------------------------------------------------ tokenizer
TOKEN = re.compile(r"""
  (?P<ws>\s+)
 |(?P<str>"(?:[^"]|"")*")
 |(?P<err>\#(?:N/A|VALUE!|DIV/0!|NAME\?|NUM!|REF!|NULL!))
 |(?P<ref>(?:(?:'(?:[^']|'')+'|[A-Za-z_][A-Za-z0-9_.]*)!)?
        (?:\$?[A-Za-z]{1,3}\$?[0-9]+(?::\$?[A-Za-z]{1,3}\$?[0-9]+)?
          |\$?[A-Za-z]{1,3}:\$?[A-Za-z]{1,3}
          |\$?[0-9]+:\$?[0-9]+)(?![A-Za-z0-9_.(]))
 |(?P<num>(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?)
 |(?P<func>[A-Za-z_][A-Za-z0-9_.]*(?=\())
 |(?P<name>(?:(?:'(?:[^']|'')+'|[A-Za-z_][A-Za-z0-9_.]*)!)?[A-Za-z_\\][A-Za-z0-9_.]*)
 |(?P<op><>|<=|>=|[-+*/^&=<>%(),;:\#{}])
""", re.X)


def tokenize(text):
    pos = 0
    out = []
    while pos < len(text):
        m = TOKEN.match(text, pos)
        if not m:
            raise ValueError(f"cannot tokenize {text!r} at {pos}")
        pos = m.end()
        kind = m.lastgroup
        if kind == "ws":
            continue
        out.append((kind, m.group()))
    out.append(("end", ""))
    return out


# ------------------------------------------------------------------ parser (to a tree)
class Parser:
    # binary precedence, higher binds tighter
    BIN = {"=": 1, "<>": 1, "<": 1, ">": 1, "<=": 1, ">=": 1, "&": 2, "+": 3, "-": 3,
           "*": 4, "/": 4, "^": 5}

    def __init__(self, text):
        self.toks = tokenize(text)
        self.i = 0

    def peek(self):
        return self.toks[self.i]

    def take(self, value=None):
        t = self.toks[self.i]
        if value is not None and t[1] != value:
            raise ValueError(f"expected {value!r}, got {t!r}")
        self.i += 1
        return t

    def parse(self):
        e = self.expr(0)
        if self.peek()[0] != "end":
            raise ValueError(f"trailing {self.peek()!r}")
        return e

    def expr(self, minprec):
        left = self.unary()
        while True:
            kind, val = self.peek()
            if kind == "op" and val in self.BIN and self.BIN[val] >= minprec:
                prec = self.BIN[val]
                self.take()
                right = self.expr(prec + 1)
                left = ("bin", val, left, right)
            else:
                break
        return left

    def unary(self):
        kind, val = self.peek()
        if kind == "op" and val in "+-":
            self.take()
            operand = self.unary()
            return ("neg", operand) if val == "-" else operand
        return self.postfix(self.primary())

    def postfix(self, e):
        while True:
            kind, val = self.peek()
            if kind == "op" and val == "%":
                self.take()
                e = ("pct", e)
            elif kind == "op" and val == "#":
                self.take()
                e = ("func", "_XLFN.ANCHORARRAY", [e])
            else:
                return e

    def primary(self):
        kind, val = self.take()
        if kind == "num":
            return ("num", float(val))
        if kind == "str":
            return ("str", val[1:-1].replace('""', '"'))
        if kind == "err":
            return ("err", val)
        if kind == "ref":
            return ("ref", val)
        if kind == "name":
            up = val.upper()
            if up in ("TRUE", "FALSE"):
                return ("bool", up == "TRUE")
            return ("name", val)
        if kind == "func":
            self.take("(")
            args = []
            if self.peek()[1] != ")":
                while True:
                    if self.peek()[1] in (",", ")"):
                        args.append(("missing",))
                    else:
                        args.append(self.expr(0))
                    if self.peek()[1] == ",":
                        self.take()
                        continue
                    break
            self.take(")")
            return ("func", val.upper(), args)
        if kind == "op" and val == "(":
            e = self.expr(0)
            self.take(")")
            return e
        if kind == "op" and val == "{":
            rows = [[]]
            while True:
                k, v = self.take()
                if v == "}":
                    break
                if v == ",":
                    continue
                if v == ";":
                    rows.append([])
                    continue
                if k == "num":
                    rows[-1].append(float(v))
                elif k == "str":
                    rows[-1].append(v[1:-1])
                elif k == "op" and v == "-":
                    rows[-1].append(-float(self.take()[1]))
            return ("array", rows)
        raise ValueError(f"unexpected token {kind} {val!r}")


# ------------------------------------------------------------------ values
class Range:
    def __init__(self, sheet, r1, c1, r2, c2):
        self.sheet, self.r1, self.c1, self.r2, self.c2 = sheet, r1, c1, r2, c2

    @property
    def shape(self):
        return (self.r2 - self.r1 + 1, self.c2 - self.c1 + 1)


def split_sheet(text):
    if "!" in text:
        s, rest = text.rsplit("!", 1)
        if s.startswith("'"):
            s = s[1:-1].replace("''", "'")
        return s, rest
    return None, text


CELL = re.compile(r"^\$?([A-Za-z]{1,3})\$?([0-9]+)$")


def parse_area(text):
    """'A1' / 'A1:B5' / 'H:H' / '3:3' -> (r1, c1, r2, c2)."""
    parts = text.split(":")
    if len(parts) == 1:
        m = CELL.match(parts[0])
        r, c = int(m.group(2)), column_index_from_string(m.group(1).upper())
        return r, c, r, c
    a, b = parts
    ma, mb = CELL.match(a), CELL.match(b)
    if ma and mb:
        r1, c1 = int(ma.group(2)), column_index_from_string(ma.group(1).upper())
        r2, c2 = int(mb.group(2)), column_index_from_string(mb.group(1).upper())
        return min(r1, r2), min(c1, c2), max(r1, r2), max(c1, c2)
    a, b = a.replace("$", ""), b.replace("$", "")
    if a.isdigit():
        return int(a), 1, int(b), 16384
    return 1, column_index_from_string(a.upper()), 1048576, column_index_from_string(b.upper())


class Evaluator:
    def __init__(self, wb):
        self.wb = wb
        self.values = {}
        self.trees = {}
        self.spills = {}          # (sheet, r, c) anchor -> (r2, c2)
        self.spill_of = {}        # cell -> anchor
        self.busy = set()
        self.max_row = {ws.title: ws.max_row for ws in wb.worksheets}
        self.max_col = {ws.title: ws.max_column for ws in wb.worksheets}
        for ws in wb.worksheets:
            for row in ws.iter_rows():
                for cell in row:
                    v = cell.value
                    if isinstance(v, ArrayFormula):
                        r1, c1, r2, c2 = parse_area(v.ref)
                        self.spills[(ws.title, r1, c1)] = (r2, c2)
                        for r in range(r1, r2 + 1):
                            for c in range(c1, c2 + 1):
                                self.spill_of[(ws.title, r, c)] = (ws.title, r1, c1)

    # -- names
    def resolve_name(self, sheet, name, env):
        key = name.upper().replace("_XLPM.", "")
        if env and key in env:
            return env[key]
        sh, nm = split_sheet(name)
        scope_sheet = sh or sheet
        ws = self.wb[scope_sheet] if scope_sheet in self.wb.sheetnames else None
        dn = None
        if ws is not None:
            for k, v in ws.defined_names.items():
                if k.upper() == nm.upper():
                    dn = v
        if dn is None and sh is None:
            for k, v in self.wb.defined_names.items():
                if k.upper() == nm.upper():
                    dn = v
        if dn is None:
            return Err(NAME)
        return self.eval_tree(("ref", dn.attr_text), scope_sheet, env)

    # -- cells
    def cell_value(self, sheet, r, c):
        key = (sheet, r, c)
        if key in self.values:
            return self.values[key]
        if key in self.spill_of and self.spill_of[key] != key:
            anchor = self.spill_of[key]
            self.cell_value(*anchor)
            return self.values.get(key)
        ws = self.wb[sheet]
        raw = ws.cell(row=r, column=c).value if (r <= self.max_row[sheet] and c <= self.max_col[sheet]) else None
        if isinstance(raw, ArrayFormula):
            text = raw.text[1:] if raw.text.startswith("=") else raw.text
            out = self.eval_formula(sheet, r, c, text)
            r2, c2 = self.spills[key]
            arr = as_array(out)
            for i in range(r, r2 + 1):
                for j in range(c, c2 + 1):
                    ii, jj = i - r, j - c
                    if len(arr) == 1:
                        ii = 0
                    if len(arr[0]) == 1:
                        jj = 0
                    try:
                        self.values[(sheet, i, j)] = arr[ii][jj]
                    except IndexError:
                        self.values[(sheet, i, j)] = Err(NA)
            return self.values[key]
        if isinstance(raw, str) and raw.startswith("="):
            out = self.eval_formula(sheet, r, c, raw[1:])
            if isinstance(out, list):
                out = out[0][0]
            self.values[key] = out
            return out
        if hasattr(raw, "year"):
            raise ValueError("dates are not used")
        self.values[key] = raw
        return raw

    def eval_formula(self, sheet, r, c, text):
        key = (sheet, r, c)
        if key in self.busy:
            raise ValueError(f"circular reference at {key}")
        self.busy.add(key)
        try:
            tree = self.trees.get(text)
            if tree is None:
                tree = Parser(text).parse()
                self.trees[text] = tree
            out = self.eval_tree(tree, sheet, None)
            out = deref(self, out)
            if isinstance(out, float) and (math.isnan(out) or math.isinf(out)):
                out = Err(NUM)
            return out
        except XLError as e:
            return Err(e.code)
        finally:
            self.busy.discard(key)

    def anchor_range(self, rng):
        key = (rng.sheet, rng.r1, rng.c1)
        if key not in self.spills:
            return Err(REF)
        r2, c2 = self.spills[key]
        return Range(rng.sheet, rng.r1, rng.c1, r2, c2)

    # -- the tree walk
    def eval_tree(self, t, sheet, env):
        kind = t[0]
        if kind == "num":
            return t[1]
        if kind == "str":
            return t[1]
        if kind == "bool":
            return t[1]
        if kind == "err":
            return Err(t[1])
        if kind == "missing":
            return None
        if kind == "array":
            return [list(row) for row in t[1]]
        if kind == "ref":
            sh, area = split_sheet(t[1])
            sh = sh or sheet
            if sh not in self.wb.sheetnames:
                return Err(REF)
            r1, c1, r2, c2 = parse_area(area)
            r2 = min(r2, max(self.max_row[sh], r1))
            c2 = min(c2, max(self.max_col[sh], c1))
            return Range(sh, r1, c1, r2, c2)
        if kind == "name":
            return self.resolve_name(sheet, t[1], env)
        if kind == "neg":
            return elementwise(lambda x: -num(x), deref(self, self.eval_tree(t[1], sheet, env)))
        if kind == "pct":
            return elementwise(lambda x: num(x) / 100, deref(self, self.eval_tree(t[1], sheet, env)))
        if kind == "bin":
            op = t[1]
            a = deref(self, self.eval_tree(t[2], sheet, env))
            b = deref(self, self.eval_tree(t[3], sheet, env))
            return elementwise2(lambda x, y: binop(op, x, y), a, b)
        if kind == "func":
            return self.call(t[1], t[2], sheet, env)
        raise ValueError(kind)

    def call(self, fname, args, sheet, env):
        f = fname
        for prefix in ("_XLFN._XLWS.", "_XLFN.", "_XLWS."):
            if f.startswith(prefix):
                f = f[len(prefix):]
        if f == "LET":
            env = dict(env or {})
            for i in range(0, len(args) - 1, 2):
                nm = args[i][1]
                nm = nm.upper().replace("_XLPM.", "")
                env[nm] = deref(self, self.eval_tree(args[i + 1], sheet, env))
            return self.eval_tree(args[-1], sheet, env)
        if f == "IF":
            cond = deref(self, self.eval_tree(args[0], sheet, env))
            if isinstance(cond, list):
                a = deref(self, self.eval_tree(args[1], sheet, env))
                b = deref(self, self.eval_tree(args[2], sheet, env)) if len(args) > 2 else False
                return elementwise3(lambda c, x, y: x if truth(c) else y, cond, a, b)
            if isinstance(cond, Err):
                return cond
            if truth(cond):
                return self.eval_tree(args[1], sheet, env)
            return self.eval_tree(args[2], sheet, env) if len(args) > 2 else False
        if f == "IFS":
            conds = [deref(self, self.eval_tree(args[i], sheet, env)) for i in range(0, len(args), 2)]
            if any(isinstance(c, list) for c in conds):
                vals = [deref(self, self.eval_tree(args[i], sheet, env)) for i in range(1, len(args), 2)]
                shape = next(c for c in conds if isinstance(c, list))
                out = []
                for i in range(len(shape)):
                    row = []
                    for j in range(len(shape[0])):
                        res = Err(NA)
                        for cnd, val in zip(conds, vals):
                            cv = pick(cnd, i, j)
                            if isinstance(cv, Err):
                                res = cv
                                break
                            if truth(cv):
                                res = pick(val, i, j)
                                break
                        row.append(res)
                    out.append(row)
                return out
            for i in range(0, len(args), 2):
                if isinstance(conds[i // 2], Err):
                    return conds[i // 2]
                if truth(conds[i // 2]):
                    return self.eval_tree(args[i + 1], sheet, env)
            return Err(NA)
        if f == "IFERROR":
            v = deref(self, self.eval_tree(args[0], sheet, env))
            if isinstance(v, Err):
                return deref(self, self.eval_tree(args[1], sheet, env))
            return v
        if f == "ANCHORARRAY":
            rng = self.eval_tree(args[0], sheet, env)
            return self.anchor_range(rng)
        if f == "__XLUDF.DUMMYFUNCTION":
            return Err(NAME)
        vals = [self.eval_tree(a, sheet, env) for a in args]
        fn = FUNCS.get(f)
        if fn is None:
            return Err(NAME)
        try:
            return fn(self, vals)
        except XLError as e:
            return Err(e.code)
        except (ValueError, ZeroDivisionError, OverflowError):
            return Err(NUM)

    def run(self):
        for ws in self.wb.worksheets:
            for row in ws.iter_rows():
                for cell in row:
                    self.cell_value(ws.title, cell.row, cell.column)
        return self.values


# ------------------------------------------------------------------ helpers
def deref(ev, v):
    if isinstance(v, Range):
        if v.shape == (1, 1):
            return ev.cell_value(v.sheet, v.r1, v.c1)
        return [[ev.cell_value(v.sheet, r, c) for c in range(v.c1, v.c2 + 1)]
                for r in range(v.r1, v.r2 + 1)]
    return v


def as_array(v):
    if isinstance(v, list):
        return v
    return [[v]]


def pick(v, i, j):
    if not isinstance(v, list):
        return v
    ii = 0 if len(v) == 1 else i
    jj = 0 if len(v[0]) == 1 else j
    try:
        return v[ii][jj]
    except IndexError:
        return Err(NA)


def elementwise(fn, a):
    if isinstance(a, list):
        return [[safe(fn, x) for x in row] for row in a]
    return safe(fn, a)


def elementwise2(fn, a, b):
    if isinstance(a, list) or isinstance(b, list):
        ra = len(a) if isinstance(a, list) else 1
        rb = len(b) if isinstance(b, list) else 1
        ca = len(a[0]) if isinstance(a, list) else 1
        cb = len(b[0]) if isinstance(b, list) else 1
        rows, cols = max(ra, rb), max(ca, cb)
        return [[safe2(fn, pick(a, i, j), pick(b, i, j)) for j in range(cols)] for i in range(rows)]
    return safe2(fn, a, b)


def elementwise3(fn, c, a, b):
    shape = next(x for x in (c, a, b) if isinstance(x, list))
    return [[fn(pick(c, i, j), pick(a, i, j), pick(b, i, j)) for j in range(len(shape[0]))]
            for i in range(len(shape))]


def safe(fn, x):
    if isinstance(x, Err):
        return x
    try:
        return fn(x)
    except XLError as e:
        return Err(e.code)


def safe2(fn, x, y):
    if isinstance(x, Err):
        return x
    if isinstance(y, Err):
        return y
    try:
        return fn(x, y)
    except XLError as e:
        return Err(e.code)
    except ZeroDivisionError:
        return Err(DIV0)


def num(x):
    if x is None:
        return 0.0
    if isinstance(x, bool):
        return 1.0 if x else 0.0
    if isinstance(x, (int, float)):
        return float(x)
    if isinstance(x, str):
        try:
            return float(x.strip())
        except ValueError:
            raise XLError(VALUE)
    if isinstance(x, Err):
        raise XLError(x.code)
    raise XLError(VALUE)


def truth(x):
    if isinstance(x, str):
        if x.upper() in ("TRUE", "FALSE"):
            return x.upper() == "TRUE"
        raise XLError(VALUE)
    return num(x) != 0


def text(x):
    if x is None:
        return ""
    if isinstance(x, bool):
        return "TRUE" if x else "FALSE"
    if isinstance(x, float):
        if x == int(x) and abs(x) < 1e15:
            return str(int(x))
        return repr(x)
    return str(x)


def compare(x, y):
    """-1, 0, 1 with Excel's ordering: numbers < text < booleans; empty is 0 or ""."""
    def rank(v):
        if isinstance(v, bool):
            return 2
        if isinstance(v, str):
            return 1
        return 0
    if x is None:
        x = "" if isinstance(y, str) else (False if isinstance(y, bool) else 0.0)
    if y is None:
        y = "" if isinstance(x, str) else (False if isinstance(x, bool) else 0.0)
    rx, ry = rank(x), rank(y)
    if rx != ry:
        return -1 if rx < ry else 1
    if rx == 1:
        a, b = x.upper(), y.upper()
        return (a > b) - (a < b)
    a, b = float(x), float(y)
    if approx_eq(a, b):
        return 0
    return -1 if a < b else 1


def binop(op, x, y):
    if op in ("=", "<>", "<", ">", "<=", ">="):
        c = compare(x, y)
        return {"=": c == 0, "<>": c != 0, "<": c < 0, ">": c > 0, "<=": c <= 0, ">=": c >= 0}[op]
    if op == "&":
        return text(x) + text(y)
    a, b = num(x), num(y)
    if op == "+":
        return approx_add(a, b)
    if op == "-":
        return approx_add(a, -b)
    if op == "*":
        return a * b
    if op == "/":
        if b == 0:
            raise XLError(DIV0)
        return a / b
    if op == "^":
        if a == 0 and b < 0:
            raise XLError(DIV0)
        try:
            r = a ** b
        except OverflowError:
            raise XLError(NUM)
        if isinstance(r, complex):
            raise XLError(NUM)
        return r
    raise ValueError(op)


def flat_numbers(ev, vals, direct_text_error=True):
    """Numbers for aggregates: ranges/arrays skip text, blanks and booleans; direct args count."""
    out = []
    for v in vals:
        if isinstance(v, Range):
            v = deref(ev, v)
            if not isinstance(v, list):
                v = [[v]]
            for row in v:
                for x in row:
                    if isinstance(x, Err):
                        raise XLError(x.code)
                    if isinstance(x, (int, float)) and not isinstance(x, bool):
                        out.append(float(x))
        elif isinstance(v, list):
            for row in v:
                for x in row:
                    if isinstance(x, Err):
                        raise XLError(x.code)
                    if isinstance(x, (int, float)) and not isinstance(x, bool):
                        out.append(float(x))
        elif v is None:
            continue
        else:
            out.append(num(v))
    return out


def scalar(ev, v):
    v = deref(ev, v)
    if isinstance(v, list):
        v = v[0][0]
    if isinstance(v, Err):
        raise XLError(v.code)
    return v


def ksum(xs):
    return math.fsum(xs)


def f_average(ev, vals):
    xs = flat_numbers(ev, vals)
    if not xs:
        raise XLError(DIV0)
    return ksum(xs) / len(xs)


def f_stdev(ev, vals, pop=False):
    xs = flat_numbers(ev, vals)
    n = len(xs)
    if n - (0 if pop else 1) <= 0:
        raise XLError(DIV0)
    mu = ksum(xs) / n
    return math.sqrt(ksum((x - mu) ** 2 for x in xs) / (n if pop else n - 1))


def f_count(ev, vals):
    n = 0
    for v in vals:
        if isinstance(v, Range):
            v = deref(ev, v)
            if not isinstance(v, list):
                v = [[v]]
            n += sum(1 for row in v for x in row if isinstance(x, (int, float)) and not isinstance(x, bool))
        elif isinstance(v, list):
            n += sum(1 for row in v for x in row if isinstance(x, (int, float)) and not isinstance(x, bool))
        elif isinstance(v, (int, float)) and not isinstance(v, bool):
            n += 1
    return float(n)


def f_counta(ev, vals):
    n = 0
    for v in vals:
        v = deref(ev, v)
        if isinstance(v, list):
            n += sum(1 for row in v for x in row if x is not None)
        elif v is not None:
            n += 1
    return float(n)


def as_vector(ev, v):
    v = deref(ev, v)
    if not isinstance(v, list):
        return [v]
    if len(v) == 1:
        return list(v[0])
    return [row[0] for row in v]


def f_match(ev, vals):
    x = scalar(ev, vals[0])
    vec = as_vector(ev, vals[1])
    mode = num(scalar(ev, vals[2])) if len(vals) > 2 else 1
    if mode == 0:
        for i, y in enumerate(vec):
            if y is not None and not isinstance(y, Err) and compare(x, y) == 0:
                return float(i + 1)
        raise XLError(NA)
    best = None
    for i, y in enumerate(vec):
        if isinstance(y, (int, float)) and not isinstance(y, bool):
            if compare(y, x) <= 0:
                best = i
            else:
                break
    if best is None:
        raise XLError(NA)
    return float(best + 1)


def f_index(ev, vals):
    arr = deref(ev, vals[0])
    if not isinstance(arr, list):
        arr = [[arr]]
    r = int(num(scalar(ev, vals[1]))) if len(vals) > 1 and vals[1] is not None else 0
    c = int(num(scalar(ev, vals[2]))) if len(vals) > 2 and vals[2] is not None else 0
    if len(arr) == 1 and c == 0:
        r, c = 1, r
    if len(arr[0]) == 1 and c == 0:
        c = 1
    try:
        return arr[r - 1][c - 1]
    except IndexError:
        raise XLError(REF)


def f_vlookup(ev, vals):
    x = scalar(ev, vals[0])
    arr = deref(ev, vals[1])
    colno = int(num(scalar(ev, vals[2])))
    exact = len(vals) > 3 and not truth(scalar(ev, vals[3]))
    if exact:
        for row in arr:
            if row[0] is not None and compare(x, row[0]) == 0:
                return row[colno - 1]
        raise XLError(NA)
    best = None
    for row in arr:
        if compare(row[0], x) <= 0:
            best = row
    if best is None:
        raise XLError(NA)
    return best[colno - 1]


def f_xlookup(ev, vals):
    x = scalar(ev, vals[0])
    look = as_vector(ev, vals[1])
    ret = as_vector(ev, vals[2])
    for i, y in enumerate(look):
        if y is not None and not isinstance(y, Err) and compare(x, y) == 0:
            return ret[i]
    if len(vals) > 3 and vals[3] is not None:
        return scalar(ev, vals[3])
    raise XLError(NA)


def f_sequence(ev, vals):
    rows = int(num(scalar(ev, vals[0])))
    cols = int(num(scalar(ev, vals[1]))) if len(vals) > 1 and vals[1] is not None else 1
    start = num(scalar(ev, vals[2])) if len(vals) > 2 and vals[2] is not None else 1.0
    step = num(scalar(ev, vals[3])) if len(vals) > 3 and vals[3] is not None else 1.0
    return [[start + (i * cols + j) * step for j in range(cols)] for i in range(rows)]


def f_filter(ev, vals):
    arr = deref(ev, vals[0])
    inc = deref(ev, vals[1])
    if not isinstance(arr, list):
        arr = [[arr]]
    if not isinstance(inc, list):
        inc = [[inc]]
    out = []
    if len(inc) == len(arr):
        for row, flag in zip(arr, inc):
            if truth(flag[0]):
                out.append(row)
    else:
        cols = [j for j, flag in enumerate(inc[0]) if truth(flag)]
        out = [[row[j] for j in cols] for row in arr]
    if not out or not out[0]:
        if len(vals) > 2:
            return scalar(ev, vals[2])
        raise XLError("#CALC!")
    return out


def f_round(ev, vals):
    x = num(scalar(ev, vals[0]))
    d = int(num(scalar(ev, vals[1]))) if len(vals) > 1 else 0
    q = 10.0 ** d
    y = abs(x) * q
    # round half away from zero, on the 15-digit value as spreadsheets do
    y = float(f"{y:.15g}")
    r = math.floor(y + 0.5) / q
    return math.copysign(r, x)


def f_isnumber(ev, vals):
    v = deref(ev, vals[0])
    if isinstance(v, list):
        return [[isinstance(x, (int, float)) and not isinstance(x, bool) for x in row] for row in v]
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def f_value(ev, vals):
    v = deref(ev, vals[0])
    return elementwise(lambda x: num(x) if not isinstance(x, str) else num(x.strip()), v)


def f_left(ev, vals):
    v = deref(ev, vals[0])
    n = int(num(scalar(ev, vals[1]))) if len(vals) > 1 else 1
    return elementwise(lambda x: text(x)[:n], v)


def f_find(ev, vals):
    needle = text(scalar(ev, vals[0]))
    hay = deref(ev, vals[1])
    def one(h):
        i = text(h).find(needle)
        if i < 0:
            raise XLError(VALUE)
        return float(i + 1)
    return elementwise(one, hay)


def f_row(ev, vals):
    if not vals:
        raise ValueError("ROW() needs the current cell")
    rng = vals[0]
    return [[float(r)] for r in range(rng.r1, rng.r2 + 1)] if rng.shape[0] > 1 else float(rng.r1)


def math1(fn):
    def f(ev, vals):
        v = deref(ev, vals[0])
        return elementwise(lambda x: fn(num(x)), v)
    return f


def f_sqrt(x):
    if x < 0:
        raise XLError(NUM)
    return math.sqrt(x)


def f_ln(x):
    if x <= 0:
        raise XLError(NUM)
    return math.log(x)


def f_log10(x):
    if x <= 0:
        raise XLError(NUM)
    return math.log10(x)


def f_log(ev, vals):
    x = num(scalar(ev, vals[0]))
    base = num(scalar(ev, vals[1])) if len(vals) > 1 else 10.0
    if x <= 0:
        raise XLError(NUM)
    return math.log10(x) if base == 10.0 else math.log(x) / math.log(base)


def f_max(ev, vals):
    xs = flat_numbers(ev, vals)
    return max(xs) if xs else 0.0


def f_min(ev, vals):
    xs = flat_numbers(ev, vals)
    return min(xs) if xs else 0.0


def f_and(ev, vals):
    return all(truth(scalar(ev, v)) for v in vals)


def f_or(ev, vals):
    return any(truth(scalar(ev, v)) for v in vals)


def f_lookup_last(ev, vals):
    raise XLError(NAME)


def f_sort(ev, vals):
    arr = deref(ev, vals[0])
    if not isinstance(arr, list):
        arr = [[arr]]
    idx = int(num(scalar(ev, vals[1]))) if len(vals) > 1 and vals[1] is not None else 1
    order = num(scalar(ev, vals[2])) if len(vals) > 2 and vals[2] is not None else 1
    def key(row):
        v = row[idx - 1]
        return (0, v) if isinstance(v, (int, float)) and not isinstance(v, bool) else (1, text(v))
    return sorted(arr, key=key, reverse=order < 0)


def f_large(ev, vals):
    xs = sorted(flat_numbers(ev, [vals[0]]), reverse=True)
    k = int(num(scalar(ev, vals[1])))
    if k < 1 or k > len(xs):
        raise XLError(NUM)
    return xs[k - 1]


FUNCS = {
    "SORT": f_sort,
    "LARGE": f_large,
    "SUM": lambda ev, v: ksum(flat_numbers(ev, v)),
    "AVERAGE": f_average,
    "MAX": f_max,
    "MIN": f_min,
    "COUNT": f_count,
    "COUNTA": f_counta,
    "STDEV": f_stdev,
    "STDEV.S": f_stdev,
    "STDEVP": lambda ev, v: f_stdev(ev, v, pop=True),
    "STDEV.P": lambda ev, v: f_stdev(ev, v, pop=True),
    "MATCH": f_match,
    "INDEX": f_index,
    "VLOOKUP": f_vlookup,
    "XLOOKUP": f_xlookup,
    "SEQUENCE": f_sequence,
    "FILTER": f_filter,
    "ROUND": f_round,
    "ISNUMBER": f_isnumber,
    "VALUE": f_value,
    "LEFT": f_left,
    "FIND": f_find,
    "SQRT": math1(f_sqrt),
    "TANH": math1(math.tanh),
    "COSH": math1(math.cosh),
    "EXP": math1(math.exp),
    "ATAN": math1(math.atan),
    "LN": math1(f_ln),
    "LOG10": math1(f_log10),
    "LOG": f_log,
    "ABS": math1(abs),
    "PI": lambda ev, v: math.pi,
    "TRUE": lambda ev, v: True,
    "FALSE": lambda ev, v: False,
    "AND": f_and,
    "OR": f_or,
    "ROW": lambda ev, v: f_row(ev, v),
    "ROWS": lambda ev, v: float(v[0].shape[0]) if isinstance(v[0], Range) else float(len(v[0])),
}


def evaluate(wb):
    sys.setrecursionlimit(200000)
    ev = Evaluator(wb)
    return ev.run(), ev


def evaluate_deep(wb):
    """Run evaluate() on a thread with a large stack (time-step chains recurse deeply)."""
    import threading
    box = {}

    def work():
        try:
            box["out"] = evaluate(wb)
        except BaseException as e:  # re-raised below
            box["err"] = e
    threading.stack_size(512 * 1024 * 1024)
    th = threading.Thread(target=work)
    th.start()
    th.join()
    if "err" in box:
        raise box["err"]
    return box["out"]
