"""Generated grids of Excel semantics cases, for the differential test against LibreOffice.

One workbook: sheet ``D`` holds data (numbers, near-equal floats, numeric and other text,
blanks, typed errors, sorted keys); sheets ``Calc`` and ``Calc2`` hold formulas using every
function the fast engine implements, over those cells, ranges (reversed and whole-column
ones too), literals, a workbook name and sheet-scoped names. Seeded, so the same grid each
run. Booleans are left out of the data cells: LibreOffice stores TRUE and FALSE as the
numbers 1 and 0, so a range holding one counts it (Excel does not). XLOOKUP is left out:
LibreOffice 7.4 does not have it (the unit tables cover it). See the README for every
documented difference.
"""

from __future__ import annotations

import random
import re
import zipfile
from pathlib import Path

from openpyxl import Workbook
from openpyxl.workbook.defined_name import DefinedName

NUMBERS = [1.65, 1.6500000000000008, 0.1, 0.2, 0.30000000000000004, -2.5, 3, 1e-05,
           12345.678, 0, -0.5, 2.5, 100, 7, 0.05]
MIXED = [3, "x", None, "3", "#N/A", -1.5, "abc", None, 2.5, "#DIV/0!", "Apple", " 2.5 ",
         "50%", 1.65, "1e3"]
SORTED = [0.5 * (i + 1) for i in range(15)]
KEYS = ["apple", "banana", "cherry", "date", "elder", "fig", "grape", "honeydew", "kiwi",
        "lemon", "mango", "nectarine", "orange", "papaya", "quince"]
OTHER = [2, -1, 0.5, 4, 3.25, -7, 1, 0, 8, 2.5, 6, -0.25, 9, 1.5, 10]
DESC = list(reversed(SORTED))
N = 15

A = [f"D!A{i}" for i in range(1, N + 1)]
B = [f"D!B{i}" for i in range(1, N + 1)]
SCALARS = A + B + ["D!Z1"]   # Z1: blank
LITERALS = ["2", "0.5", "-3", "1E3", "2.5E-1", '"3"', '"x"', '"50%"', '""', "0"]
RANGES = ["D!A1:A15", "D!A3:A7", "D!B1:B15", "D!E1:E15", "D!A7:A3", "D!A:A", "D!B:B",
          "D!A1:B4", "D!A1:E3"]


def _data(ws):
    for i in range(N):
        r = i + 1
        ws.cell(r, 1, NUMBERS[i])
        v = MIXED[i]
        if v is not None:
            ws.cell(r, 2, v)
            if isinstance(v, str) and v.startswith("#"):
                ws.cell(r, 2).data_type = "e"
        ws.cell(r, 3, SORTED[i])
        ws.cell(r, 4, KEYS[i])
        ws.cell(r, 5, OTHER[i])
        ws.cell(r, 6, DESC[i])
    for j in range(N):             # a row for HLOOKUP: keys in row 20, values in row 21
        ws.cell(20, 8 + j, SORTED[j])
        ws.cell(21, 8 + j, OTHER[j])


def _formulas(rng: random.Random) -> list[str]:
    pick = rng.choice
    s = lambda: pick(SCALARS + LITERALS)          # noqa: E731
    a = lambda: pick(A)                           # noqa: E731
    num = lambda: pick(A + ["2", "0.5", "-3", "1E3"])  # noqa: E731
    out: list[str] = []
    add = out.append
    # operators over every kind of value
    for op in ["+", "-", "*", "/", "^", "&", "=", "<>", "<", "<=", ">", ">="]:
        for _ in range(8):
            add(f"{s()}{op}{s()}")
    for _ in range(6):
        add(f"-{s()}")
        add(f"{s()}%")
        add(f"--{s()}")
    # the floating-point trap: cancellation snaps to 0
    add("D!A1-D!A2")
    add("D!A2-D!A1")
    add("IF(D!A1-D!A2>=0,1,2)")
    add("(D!A3+D!A4)-D!A5")
    add("D!A5-D!A3-D!A4")
    add("D!A1=D!A2")
    add("1.65+(-D!A2)")
    add("D!A2&\"\"")
    add("(D!A3+D!A4)&\"\"")
    add("1/3&\"\"")
    add("12345678901234567&\"\"")
    add("1E-5&\"\"")
    # math
    for f in ["ABS", "SQRT", "EXP", "LN", "LOG10", "SIN", "COS", "TAN", "ASIN", "ACOS", "ATAN",
              "SINH", "COSH", "TANH", "DEGREES", "RADIANS", "SIGN", "INT"]:
        for _ in range(4):
            add(f"{f}({s()})")
    add("PI()")
    for _ in range(4):
        add(f"LOG({num()},{pick(['10', '2', '0.5'])})")
        add(f"POWER({num()},{pick(['2', '0.5', '-1', '3'])})")
        add(f"ATAN2({num()},{num()})")
        add(f"MOD({num()},{pick(['2', '-2', '0.75', '3'])})")
    for f in ["ROUND", "ROUNDUP", "ROUNDDOWN", "TRUNC"]:
        for _ in range(5):
            add(f"{f}({s()},{pick(['0', '1', '2', '-1', '3'])})")
    add("ROUND(1.005,2)")
    add("ROUND(0.285,2)")
    add("ROUND(2.5,0)")
    add("ROUND(-2.5,0)")
    add("ROUND(1,400)")
    add("ROUND(1234.5678,-2)")
    add("ROUNDUP(-1.234,1)")
    add("ROUNDDOWN(-1.239,2)")
    for f in ["CEILING", "FLOOR"]:
        for x, sig in [("2.5", "1"), ("-2.5", "-2"), ("1.1", "0.1"), ("7", "2"), ("0.3", "0.1"),
                       ("D!A9", "0.5"), ("D!A6", "-1"), ("D!A6", "1")]:
            add(f"{f}({x},{sig})")
    # statistics
    for f in ["SUM", "COUNT", "COUNTA", "AVERAGE", "MIN", "MAX", "MEDIAN", "STDEV",
              "_xlfn.STDEV.S", "_xlfn.STDEV.P", "STDEVA", "VAR", "_xlfn.VAR.S", "_xlfn.VAR.P"]:
        for _ in range(4):
            args = [pick(RANGES)] + [num() for _ in range(rng.randrange(0, 3))]
            add(f"{f}({','.join(args)})")
    add('SUM(D!A1:A15,"3",TRUE)')
    add('AVERAGE(D!A3:A7,"2.5")')
    add("SUM(D!A2:A1)")
    add("SUM(D!A:A)")
    add("COUNT(D!B:B)")
    add("COUNTBLANK(D!B1:B15)")
    add("COUNTBLANK(D!A1:B15)")
    for crit in ["3", '">2"', '"<=1.65"', '"<>3"', '"x"', '"a*"', '""', '">=0.1"', '"=3"',
                 '"<0"', "D!A1"]:
        add(f"COUNTIF(D!B1:B15,{crit})")
        add(f"COUNTIF(D!A1:A15,{crit})")
        add(f"SUMIF(D!A1:A15,{crit},D!E1:E15)")
        add(f"SUMIF(D!A1:A15,{crit})")
        add(f"AVERAGEIF(D!A1:A15,{crit},D!E1:E15)")
    add('COUNTIF(D!D1:D15,"*an*")')
    add('COUNTIF(D!D1:D15,"?ig")')
    add('SUMIF(D!D1:D15,">m",D!E1:E15)')
    for k in ["1", "2", "5", "15", "16", "0"]:
        add(f"LARGE(D!A1:A15,{k})")
        add(f"SMALL(D!B1:B15,{k})")
    for x in ["D!A1", "D!A2", "D!A4", "3", "2.5"]:
        add(f"RANK({x},D!A1:A15)")
        add(f"RANK({x},D!A1:A15,1)")
    add("SUMPRODUCT(D!A1:A15,D!E1:E15)")
    add("SUMPRODUCT(D!B1:B15,D!E1:E15)")
    add("SUMPRODUCT((D!A1:A15>1)*D!E1:E15)")
    add("SUMPRODUCT((D!C1:C15<=3)*(D!E1:E15>0),D!A1:A15)")
    add("SUMPRODUCT(D!A1:A5,D!E1:E4)")
    add("SUMPRODUCT(ABS(D!E1:E15))")
    add("SUMPRODUCT(1)")
    # logic
    for _ in range(8):
        add(f"IF({s()},{s()},{s()})")
        add(f"IF({s()}>{s()},{s()})")
    add('IF(D!Z1,"yes","no")')
    add("IF(D!A1>1,,)")
    for f in ["AND", "OR", "_xlfn.XOR"]:
        for args in [["D!A1>1", "D!A2<2"], ["D!A1:A15"], ["D!B1:B2"], ["1", "0"], ["D!A10"],
                     ["D!A1>1", "D!B3"]]:
            add(f"{f}({','.join(args)})")
    for x in ["D!A10", "D!A1", "1", "0", "D!A1>5"]:
        add(f"NOT({x})")
    add("TRUE()+1")
    add("FALSE()*3")
    add("TRUE+TRUE")
    for _ in range(5):
        add(f"IFERROR({s()}/{s()},-1)")
        add(f"_xlfn.IFNA({pick(B)},\"na\")")
    add('_xlfn.IFS(D!A1>2,"a",D!A1>1,"b")')
    add('_xlfn.IFS(D!A1>2,"a",D!A1>5,"b")')
    add("CHOOSE(2,D!A1,D!A2,D!A3)")
    add("CHOOSE(4,D!A1,D!A2,D!A3)")
    add("SUM(CHOOSE(2,D!A1:A3,D!E1:E3))")
    # lookup and reference
    for k in ["1", "3", "15", "16", "0"]:
        add(f"INDEX(D!C1:C15,{k})")
    add("INDEX(D!A1:E15,3,5)")
    add("INDEX(D!A1:E15,16,1)")
    add("SUM(INDEX(D!A1:E15,0,5))")
    add("INDEX(D!H20:V20,3)")
    for x in ["2", "2.25", "0.1", "7.5", "8", "D!A1"]:
        add(f"MATCH({x},D!C1:C15,0)")
        add(f"MATCH({x},D!C1:C15,1)")
        add(f"MATCH({x},D!C1:C15)")
        add(f"MATCH({x},D!F1:F15,-1)")
        add(f"VLOOKUP({x},D!C1:E15,3)")
        add(f"VLOOKUP({x},D!C1:E15,3,FALSE)")
        add(f"HLOOKUP({x},D!H20:V21,2,TRUE)")
        add(f"LOOKUP({x},D!C1:C15,D!E1:E15)")
    for key in ['"cherry"', '"CHERRY"', '"c*"', '"zzz"', '"b?nana"']:
        add(f"MATCH({key},D!D1:D15,0)")
        add(f"VLOOKUP({key},D!D1:E15,2,FALSE)")
    add('VLOOKUP("lime",D!D1:E15,2,TRUE)')
    add("VLOOKUP(3,D!C1:E15,4)")
    add("VLOOKUP(3,D!C1:E15,0)")
    add("OFFSET(D!A1,2,0)")
    add("SUM(OFFSET(D!A1,1,0,3,1))")
    add("SUM(OFFSET(D!A1,0,0,2,2))")
    add("OFFSET(D!A1,-1,0)")
    add("ROW()")
    add("COLUMN()")
    add("ROW(D!B7)")
    add("COLUMN(D!E3)")
    add("ROWS(D!A1:E15)")
    add("COLUMNS(D!A1:E15)")
    add("ROWS(D!A7:A3)")
    add('INDIRECT("D!A3")')
    add('INDIRECT("D!A"&(1+2))')
    add('SUM(INDIRECT("D!A1:A4"))')
    add("INDIRECT(\"'D'!C2\")")
    add('INDIRECT("R2C3",FALSE)')
    # information
    for f in ["ISNUMBER", "ISBLANK", "ISERROR", "ISNA", "ISTEXT"]:
        for x in B[:10] + ["D!Z1", '"x"', "1", "NA()", "1/0"]:
            add(f"{f}({x})")
    add("NA()")
    # text
    for fmt in ["0.00", "0", "0%", "0.0%", "0.00E+00", "#,##0.0", "#,##0", "0.0##"]:
        for x in ["1.0051", "1234.5678", "-0.25", "D!A9", "D!A1", "0.2335", "0.00051"]:
            add(f'TEXT({x},"{fmt}")')
    for x in B + ["12", '"1,000"', '"-1.5e2"']:
        add(f"VALUE({x})")
    add("_xlfn.CONCAT(D!D1:D3)")
    add("_xlfn.CONCAT(D!A1:A3,\"-\",D!B1:B2)")
    add('CONCATENATE("a",D!A1,D!B2,1/4)')
    for x in ['"Rocket"', "D!A9", "D!D3", "12.5"]:
        for f in ["LEFT({x},2)", "RIGHT({x},3)", "LEN({x})", "LEFT({x})", "MID({x},2,3)",
                  "UPPER({x})", "LOWER({x})", "TRIM(\"  a  b \")"]:
            add(f.format(x=x))
    # names
    add("Rate*2")
    add("Local+1")
    add("Twice")
    return out


def excel_grid(path: Path, seed: int = 7) -> tuple[Path, list[tuple[str, str, str]]]:
    """Write the workbook; returns it and the (sheet, cell, formula) of every formula."""
    rng = random.Random(seed)
    wb = Workbook()
    data = wb.active
    data.title = "D"
    _data(data)
    calc = wb.create_sheet("Calc")
    calc2 = wb.create_sheet("Calc2")
    formulas = _formulas(rng)
    cells = []
    for i, f in enumerate(formulas):
        sheet = calc if i % 2 == 0 else calc2
        r, c = i // 2 % 200 + 1, i // 400 + 1
        sheet.cell(r, c, "=" + f)
        cells.append((sheet.title, sheet.cell(r, c).coordinate, f))
    wb.defined_names["Rate"] = DefinedName("Rate", attr_text="D!$A$9")
    wb.defined_names["Twice"] = DefinedName("Twice", attr_text="D!$A$7*2")
    calc.defined_names["Local"] = DefinedName("Local", attr_text="D!$A$12")
    calc2.defined_names["Local"] = DefinedName("Local", attr_text="D!$A$13")
    wb.save(path)
    _exact_floats(path, "xl/worksheets/sheet1.xml", data)
    return path, cells


def _exact_floats(path: Path, part: str, ws) -> None:
    """Write every float of ``ws`` with all its digits. openpyxl writes 16 significant
    digits, so 0.30000000000000004 would reach the file as 0.3 and 1.6500000000000008 as
    1.650000000000001: the near-equal constants this grid is for."""
    exact = {c.coordinate: repr(c.value) for row in ws.iter_rows() for c in row
             if type(c.value) is float and "%.16g" % c.value != repr(c.value)}
    with zipfile.ZipFile(path) as z:
        items = [(i, z.read(i)) for i in z.infolist()]
    with zipfile.ZipFile(path, "w", zipfile.ZIP_DEFLATED) as z:
        for info, data in items:
            if info.filename == part:
                text = data.decode()
                for ref, value in exact.items():
                    text, n = re.subn(rf'(<c r="{ref}"[^>]*><v>)[^<]*(</v>)',
                                      lambda m: m.group(1) + value + m.group(2), text)
                    assert n == 1, ref
                data = text.encode()
            z.writestr(info, data)
