"""Seeded generators of hostile input for the fuzz tests (tests/cli/test_fuzz.py): formulas from
the engine's own grammar and function list, and the grader-side files (config and weights
TOML, roster CSV, RASP .eng)."""

from __future__ import annotations

import random

from openpyxl import Workbook
from openpyxl.workbook.defined_name import DefinedName

from rocketsheet.engine.functions.registry import OUTSIDE, REGISTRY
from rocketsheet.engine.parse import BINARY_POWER
from rocketsheet.engine.values import MAX_COL, MAX_ROW
from rocketsheet.model.params import Inputs

NUMBERS = [0, 1, -1, 2, 0.1, 0.5, 3.7, 1e-308, 5e-324, 1e308, -1e308, 1e15, 2**53, 255, 256,
           32767, 1e10, -0.0, 1048576, 16384]
TEXTS = ["", "a", "a*", "*a*a*a*a*a*a*a*a*a*b", "~*", "?", "1/1/2000", "29/02/1900", "TRUE",
         "50%", "1e400", "=1", "x" * 255, "_x0001_", "A1", "S!A1", "[1]S!A1", "#N/A", " 1 ",
         "<=TRUE", ">=2", "<>", "\u00e9\u00df"]
ERRORS = ["#DIV/0!", "#N/A", "#NAME?", "#NULL!", "#NUM!", "#REF!", "#VALUE!"]
REFS = ["A1", "$B$2", "A1:C10", "A:A", "1:1", "A1:XFD1048576", "C3:A1", "T!A1:B2",
        "'T'!$A$1", "B2:B2", "A1048576", "XFD1", "F1", "F2:F5", "n1", "n2", "n3", "nope"]
FUNCTIONS = sorted(REGISTRY) + ["INDIRECT", "OFFSET", "GCD", "LAMBDA", "FOO", "WEBSERVICE"]


def _leaf(rnd: random.Random) -> str:
    k = rnd.random()
    if k < 0.3:
        x = rnd.choice(NUMBERS)
        return repr(float(x)) if isinstance(x, float) else str(x)
    if k < 0.5:
        return '"' + rnd.choice(TEXTS).replace('"', '""') + '"'
    if k < 0.55:
        return rnd.choice(["TRUE", "FALSE"])
    if k < 0.6:
        return rnd.choice(ERRORS)
    return rnd.choice(REFS)


def formula(rnd: random.Random, depth: int = 0) -> str:
    """One formula's text (without "="), nested at most 4 deep."""
    k = rnd.random()
    if depth >= 4 or k < 0.3:
        return _leaf(rnd)
    if k < 0.5:
        op = rnd.choice(sorted(BINARY_POWER))
        return f"{formula(rnd, depth + 1)}{op}{formula(rnd, depth + 1)}"
    if k < 0.55:
        return rnd.choice(["-", "+", "--"]) + formula(rnd, depth + 1)
    if k < 0.6:
        return formula(rnd, depth + 1) + "%"
    if k < 0.65:                              # reference operators
        a, b = rnd.choice(REFS), rnd.choice(REFS)
        return rnd.choice([f"{a}:{b}", f"({a} {b})", f"({a},{b})", f"{a} ({b},{a})"])
    if k < 0.7:
        return f"({formula(rnd, depth + 1)})"
    name = rnd.choice(FUNCTIONS)
    spec = REGISTRY.get(name)
    lo = spec.min_args if spec else 0
    hi = (spec.max_args if spec and spec.max_args is not None else lo + 3) if spec else 3
    n = rnd.randint(lo, max(lo, min(hi, lo + 3)))
    args = [formula(rnd, depth + 1) if rnd.random() > 0.1 else "" for _ in range(n)]
    return f"{name}({','.join(args)})"


def formula_workbook(path, rnd: random.Random, n: int = 12):
    """A workbook of data (numbers, text, logicals, errors, blanks), defined names (one
    doubling another, one cycle) and ``n`` generated formula cells in F1:Fn."""
    wb = Workbook()
    ws = wb.active
    ws.title = "S"
    other = wb.create_sheet("T")
    for r in range(1, 11):
        for c in range(1, 4):
            v = rnd.choice([rnd.choice(NUMBERS), rnd.choice(TEXTS), True, False, None,
                            rnd.choice(ERRORS)])
            if isinstance(v, str) and v.startswith("#") and v in ERRORS:
                ws.cell(r, c).value = f"={v}"
            elif isinstance(v, str) and v.startswith("="):
                ws.cell(r, c).value = "'" + v
            else:
                ws.cell(r, c).value = v
        other.cell(r, 1).value = r
    wb.defined_names["n1"] = DefinedName("n1", attr_text="S!$A$1")
    wb.defined_names["n2"] = DefinedName("n2", attr_text="n1+n1*n1")
    if rnd.random() < 0.1:
        wb.defined_names["n3"] = DefinedName("n3", attr_text="n3+1")
    texts = []
    for r in range(1, n + 1):
        text = formula(rnd)
        texts.append(text)
        ws.cell(r, 6).value = "=" + text
    wb.save(path)
    return texts


# ------------------------------------------------------------------------------------------
# Grader-side files

HOSTILE_NUMBERS = ["1e308", "-1e308", "1e-308", "5e-324", "0", "-0.0", "nan", "inf", "-inf",
                   "1" + "0" * 400, "-1", "1e30", "1e-30", "0.5", "2", "1e6", "123456789"]


def _value(rnd: random.Random) -> str:
    k = rnd.random()
    if k < 0.7:
        return rnd.choice(HOSTILE_NUMBERS)
    return rnd.choice(['"x"', "true", "[1, 2]", "{a = 1}", '""', "1979-05-27", "[]"])


def _deep(rnd: random.Random) -> str:
    depth = rnd.choice([10, 100, 1000, 5000])
    return rnd.choice(["x = " + "[" * depth + "]" * depth,
                       "x = " + "{a = " * depth + "1" + "}" * depth,
                       "\n".join("[" + ".".join(["t"] * (i + 1)) + "]" for i in range(depth))])


def _mangle(rnd: random.Random, text: str) -> str | bytes:
    k = rnd.random()
    if k < 0.05:
        return "\ufeff" + text
    if k < 0.08:
        return text.encode("utf-8") + b"\xff\xfe\x00"
    if k < 0.1:
        return text * 2000
    if k < 0.13 and text:
        i = rnd.randrange(len(text))
        return text[:i] + rnd.choice(["[", "]", '"', "=", "\n", ",", "\x00", "'"]) + text[i:]
    return text


def config_text(rnd: random.Random) -> str | bytes:
    fields = [f for f in Inputs.field_names()]
    lines = ["[inputs]"]
    for name in rnd.sample(fields, rnd.randint(0, 5)):
        lines.append(f"{name} = {_value(rnd)}")
    if rnd.random() < 0.15:
        lines.append(_deep(rnd))
    if rnd.random() < 0.1:
        lines.insert(0, rnd.choice(['rocket = "big_dog"', 'engine = "nope"', "rocket = 1"]))
    return _mangle(rnd, "\n".join(lines) + "\n")


def weights_text(rnd: random.Random) -> str | bytes:
    parts = ["simplified", "numerical", "fieldlog", "fm", "web", "comparison", "bogus"]
    lines = ["[weights]"]
    for p in rnd.sample(parts, rnd.randint(0, 4)):
        lines.append(f"{p} = {_value(rnd)}")
    if rnd.random() < 0.3:
        lines.append("[parts]")
        lines.append(f"graded = [{', '.join(repr(p) for p in rnd.sample(parts, 2))}]")
    if rnd.random() < 0.15:
        lines.append(_deep(rnd))
    return _mangle(rnd, "\n".join(lines) + "\n")


def roster_text(rnd: random.Random) -> str | bytes:
    rows = ["team,name,rest-mass,drag-coefficient,rocket_id"]
    for i in range(rnd.randint(0, 4)):
        rows.append(f"t{i:02d},Team {i},{rnd.choice(HOSTILE_NUMBERS)},"
                    f"{rnd.choice(HOSTILE_NUMBERS)},{rnd.choice(['W1', '', '=1+1', 'x' * 300])}")
    if rnd.random() < 0.1:
        rows.append("t00,dup,0.2,0.9,")
    return _mangle(rnd, "\n".join(rows) + "\n")


def eng_text(rnd: random.Random) -> str | bytes:
    lines = [";hostile", f"D12 24 70 5-0 {rnd.choice(HOSTILE_NUMBERS)} "
                         f"{rnd.choice(HOSTILE_NUMBERS)} Estes"]
    t = 0.0
    for _ in range(rnd.randint(0, 8)):
        if rnd.random() < 0.3:
            lines.append(f"{rnd.choice(HOSTILE_NUMBERS)} {rnd.choice(HOSTILE_NUMBERS)}")
        else:
            t += rnd.random()
            lines.append(f"{t:.3f} {rnd.uniform(0, 30):.3f}")
    if rnd.random() < 0.1:
        lines.append("0 " * 5000)
    return _mangle(rnd, "\n".join(lines) + "\n")
