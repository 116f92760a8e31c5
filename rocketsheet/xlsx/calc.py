"""``rocketsheet calc``: recalculate a workbook headlessly and report or store the values.

:func:`calculate` gives every formula cell's recomputed value; :func:`as_json`, :func:`as_csv`
and :func:`as_text` present them; :func:`write_with_cached_values` writes a copy of the
workbook whose formula cells carry the recomputed values as their cached values (what Excel
or LibreOffice would store after a recalculation) by xlsx.cache's one writer, never over an
existing file unless asked.
"""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

from ..engine.address import cell_ref
from ..engine.core import evaluate
from ..engine.values import XlErr, number_text
from ..errors import OutputExists, SheetNotFound
from .atomic import staged
from .cache import copy_with_cached_values
from .safetext import FORMULA_START, terminal


def calculate(wb, sheet: str | None = None, engine: str = "auto"):
    """(evaluation, {(sheet title, row, col): value}) of every formula cell and every cell
    an array formula fills, in sheet and row order; ``sheet`` limits it to one sheet
    (case-insensitive)."""
    if sheet is not None and wb.sheet(sheet) is None:
        raise SheetNotFound(f"no sheet named {sheet!r}; the sheets are "
                            + ", ".join(repr(t) for t in wb.sheets))
    ev = evaluate(wb, engine)
    spills = getattr(ev, "spills", None) or {}
    out = {}
    for title, sd in wb.sheets.items():
        if sheet is not None and title.lower() != sheet.lower():
            continue
        cells = set(sd.formulas)         # and the cells an array formula fills
        for r1, c1, r2, c2 in spills.get(title, {}).values():
            cells.update((r, c) for r in range(r1, r2 + 1) for c in range(c1, c2 + 1))
        for (r, c) in sorted(cells):
            out[(title, r, c)] = ev.get(title, r, c)
    return ev, out


def run(path, sheet: str | None = None, engine: str = "auto", fmt: str = "text",
        output=None, force: bool = False):
    """`calc` on one file: (what goes to stdout, notes, the "wrote" line or None). ``fmt`` is
    "json", "csv" or "text"; with ``output`` a copy with the values cached is written and
    nothing is printed for "text". Raises RocketsheetError for a file that cannot be read or
    evaluated, OutputExists for an output it must not replace."""
    from .reader import read_workbook
    wb = read_workbook(path)
    ev, values = calculate(wb, sheet, engine)
    if output:
        write_with_cached_values(Path(path), wb, ev, Path(output), force=force)
    if fmt == "json":
        text = as_json(values)
    elif fmt == "csv":
        text = as_csv(values)
    else:
        text = None if output else as_text(values)
    notes = [terminal(n, 2000) for n in ev.notes]
    wrote = f"wrote {terminal(str(output), 500)} ({len(values)} formula cells recalculated)" \
        if output else None
    return text, notes, wrote


def json_value(v):
    """A value as JSON shows it: numbers, text, booleans; errors as their Excel text;
    blanks as null."""
    if isinstance(v, XlErr):
        return v.code
    if isinstance(v, float) and v == int(v) and abs(v) < 2**53:
        return int(v)
    return v


def as_json(values: dict) -> str:
    return json.dumps({f"{t}!{cell_ref(r, c)}": json_value(v)
                       for (t, r, c), v in values.items()}, indent=1, ensure_ascii=False)


def _csv_safe(text: str) -> str:
    """A field a spreadsheet will not read as a formula (OWASP's CSV-injection rule, as
    safetext states it). The text is otherwise kept whole: a cell's value may be long or
    hold newlines, which CSV carries."""
    s = text.strip()
    return "'" + s if s.startswith(FORMULA_START) else s


def _display(v) -> str:
    if v is None:
        return ""
    if isinstance(v, XlErr):
        return v.code
    if isinstance(v, bool):
        return "TRUE" if v else "FALSE"
    if isinstance(v, float):
        return repr(v) if v != int(v) or abs(v) >= 1e15 else number_text(v)
    return str(v)


def as_csv(values: dict) -> str:
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["sheet", "cell", "value"])
    for (t, r, c), v in values.items():
        text = _display(v)
        if isinstance(v, float):
            w.writerow([_csv_safe(t), cell_ref(r, c), text])     # a number is not a formula
        else:
            w.writerow([_csv_safe(t), cell_ref(r, c), _csv_safe(text)])
    return buf.getvalue()


def as_text(values: dict) -> str:
    """One line a cell: sheet and text made printable by safetext.terminal (a student's
    escape sequences and control characters never reach the terminal)."""
    return "\n".join(f"{terminal(t, 60)}!{cell_ref(r, c)}\t{terminal(_display(v), 200)}"
                     for (t, r, c), v in values.items())


# ------------------------------------------------------------------------------------------
# A copy with cached values.


def write_with_cached_values(src: Path, wb, ev, out: Path, force: bool = False) -> Path:
    """Write a copy of ``src`` whose formula cells cache the recomputed values (xlsx.cache's
    rules, written as xlsx.atomic writes a file)."""
    src, out = Path(src), Path(out)
    if out.exists() and out.resolve() == src.resolve():
        raise OutputExists(f"{out} is the input workbook; write the copy elsewhere")
    if out.exists() and not force:
        raise OutputExists(f"{out} exists; use --force to overwrite it")
    if out.exists() and out.is_dir():
        raise OutputExists(f"{out} is a directory")
    out.parent.mkdir(parents=True, exist_ok=True)
    values = {title: {k: ev.get(title, *k) for k in sd.formulas}
              for title, sd in wb.sheets.items()}
    with staged(out, prefix=f".{out.name}.", suffix=".tmp", replace=force) as tmp:
        copy_with_cached_values(src, tmp, values)
    return out
