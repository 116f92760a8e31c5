"""The reference engine, the ``formulas`` package, in two uses (it is reached only through
:mod:`rocketsheet.engine.formulas_adapter`):

* :func:`fallback_cell`: one formula the fast engine does not compile, compiled by formulas
  and fed with the fast engine's own cell values. Its inputs are references, read from our
  book: formulas opens nothing, and a reference to another file is #REF! and reported.
* :func:`evaluate_formulas`: formulas.ExcelModel on the whole file (``--engine formulas``,
  the slow cross-check). It would follow references to other files, so a workbook with any
  (or with INDIRECT or OFFSET, whose targets are known only when evaluated) is refused, and a
  cycle is reported from our own dependency graph first.
"""

from __future__ import annotations

import gc
import re

from ..errors import ControlFlow
from . import formulas_adapter as F
from .address import COLUMN_UPPER, ROW, cell_name, col_index
from .functions.library import find
from .functions.registry import canonical_name
from .parse import reference_text
from .values import REF, VALUE, Range, XlErr

#: The largest block fed to formulas for one range input; a whole column is cut to the
#: sheet's used rows.
MAX_INPUT_CELLS = 200_000


def fallback_cell(book, sheet, row, col, text):
    """(closure f(dr, dc), references, outside texts) of one cell for formulas, or
    (None, why, outside texts) when formulas cannot evaluate it either."""
    unknown = [f for f in re.findall(r"([A-Za-z_][A-Za-z0-9_.]*)\(", _no_strings(text))
               if not _known(f)]
    if unknown:
        return None, f"{unknown[0].upper()}()", ()
    try:
        fn, inputs = F.compile_formula(text)
    except ValueError as e:
        return None, f"formulas cannot read it ({e})", ()
    outside, refs, readers = [], [], []
    for name in inputs:
        target = reference_text(name)
        if target is None or target[0] == "name":
            readers.append(lambda: F.error(REF))
            continue
        if target[0] == "external":
            outside.append(name)
            readers.append(lambda: F.error(REF))
            continue
        _, sh, r1, c1, r2, c2 = target
        sh = sh or sheet
        if not book.has_sheet(sh):
            readers.append(lambda: F.error(REF))
            continue
        sh = book.canonical(sh)
        refs.append((sh, r1, c1, r2, c2, (True, True, True, True)))
        if r1 == r2 and c1 == c2:
            readers.append(lambda sh=sh, r=r1, c=c1: F.to_formulas(book.get(sh, r, c)))
            continue

        def read(sh=sh, r1=r1, c1=c1, r2=r2, c2=c2):
            rows = [r for r, _, _ in book.populated(sh, r1, c1, r2, c2)]
            last = min(r2, max(rows) if rows else r1)
            if (last - r1 + 1) * (c2 - c1 + 1) > MAX_INPUT_CELLS:
                return F.error(VALUE)
            return F.grid(Range(book, sh, r1, c1, last, c2).rows())
        readers.append(read)

    def run(dr, dc):
        try:
            return F.from_formulas(fn(*[r() for r in readers]))
        except ControlFlow:        # a cycle through its inputs is the book's, not this cell's
            raise
        except Exception:          # formulas raises for what it cannot compute
            return XlErr(VALUE)
    return run, refs, tuple(outside)


def _no_strings(text):
    return re.sub(r'"(?:[^"]|"")*"', '""', text)


def _known(name: str) -> bool:
    if find(name) is not None:
        return True
    return F.implements(canonical_name(name))


# ------------------------------------------------------------------------------------------


def evaluate_formulas(wb, EvaluationError, static_checks):
    """formulas.ExcelModel on the file, with Excel comparisons; never follows external links:
    {sheet: {(row, col): value}} of every cell."""
    externals, dynamic, cycle = static_checks(wb)
    if externals or wb.external_links:
        raise EvaluationError("the workbook has external references, which the formulas "
                              "engine would follow; use --engine fast")
    if dynamic:
        raise EvaluationError(f"the workbook uses INDIRECT or OFFSET ({dynamic[0]}), which "
                              "the formulas engine could follow outside the file; use "
                              "--engine fast")
    if cycle:
        raise EvaluationError(f"circular reference: {cycle}")
    # formulas.ExcelModel leaves cyclic garbage behind as it goes; a worker process runs
    # with the cyclic collector off (the fast engine's data all stays alive), so it is on
    # here: without it the dt = 0.05 key took 409 MB instead of 300 MB.
    collecting = gc.isenabled()
    gc.enable()
    try:
        solution = _deep_stack(lambda: F.excel_model(wb.path))
    except Exception as e:
        raise EvaluationError(f"formulas could not evaluate the workbook: "
                              f"{type(e).__name__}: {str(e)[:100]}") from None
    finally:
        if not collecting:
            gc.disable()
    canon = {t.upper(): t for t in wb.sheets}
    values = {t: dict(s.constants) for t, s in wb.sheets.items()}
    ref_re = re.compile(rf"'?\[[^\]]+\](.+?)'?!\$?({COLUMN_UPPER})\$?({ROW})")
    for key, rng in solution.items():
        m = ref_re.fullmatch(str(key))
        if not m:
            continue
        sheet = canon.get(m.group(1).replace("''", "'").upper())
        if sheet is None:
            continue
        r, c = int(m.group(3)), col_index(m.group(2))
        if (r, c) not in wb.sheets[sheet].formulas:
            continue
        values[sheet][(r, c)] = F.solution_value(rng, cell_name(sheet, r, c))
    for title, sheet in wb.sheets.items():   # cells formulas did not return
        for k in sheet.formulas:
            if k not in values[title] or k in sheet.constants:
                values[title].setdefault(k, None)
    return values


#: formulas.ExcelModel recurses once per precedent in a chain: a dt = 0.01 table needs a
#: deeper stack than Python's default. It runs in a thread with this much stack.
DEEP_STACK_BYTES = 512 * 2**20
DEEP_RECURSION_LIMIT = 200_000


def _deep_stack(fn):
    """Run ``fn`` in a thread with a large stack and a high recursion limit."""
    import sys
    import threading
    result: dict = {}

    def run():
        try:
            result["value"] = fn()
        except BaseException as e:  # re-raised in the caller's thread
            result["error"] = e
    old_limit = sys.getrecursionlimit()
    old_size = threading.stack_size()
    try:
        threading.stack_size(DEEP_STACK_BYTES)
        sys.setrecursionlimit(max(old_limit, DEEP_RECURSION_LIMIT))
        t = threading.Thread(target=run, name="formulas-excelmodel")
        t.start()
        t.join()
    finally:
        threading.stack_size(old_size)
        sys.setrecursionlimit(old_limit)
    if "error" in result:
        raise result["error"]
    return result["value"]

