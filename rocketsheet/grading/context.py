"""What every part's checks share: the workbook, its values, the report, value checks."""

from __future__ import annotations

from ..engine.values import XlErr
from . import formula
from .locate import Found, Labels
from .report import Check, Report, Tolerances, fmt, is_num


class Context:
    def __init__(self, wb, ev, tol: Tolerances, report: Report):
        from ..engine.program import Program
        self.wb, self.ev, self.tol, self.report = wb, ev, tol, report
        self.program = Program(wb, ev)
        #: sheets the builder adds for the comparison and the grader's own report (the
        #: Flights sheet; the Runs sheet's flights at the other burn time): no part's table.
        #: Known by their name and their title, so a team's own "Flights" sheet (its field
        #: log, say) is looked at like any other
        self.report_sheets = report_sheets(wb)
        self.labels = Labels(wb)
        self.tables: dict = {}          #: (sheet, kind) -> FoundTable | None
        self.claimed: set = set()       #: (sheet, row, col) of cells some part checks
        self.apogees: dict = {}         #: part -> Found of the apogee cell it checked
        self.input_cells: dict = {}     #: (sheet, row, col) -> input role (numerical part)
        self.memo: dict = {}            #: what parts derive from the workbook alone, by name

    def tables_found(self) -> list:
        """The workbook's time-step tables (found once; both table parts ask)."""
        if "tables" not in self.memo:
            from .table import find_tables
            self.memo["tables"] = find_tables(self.program, skip=self.report_sheets)
        return self.memo["tables"]

    def value(self, f: Found | None):
        if f is None:
            return None
        return self.ev.get(f.sheet, f.row, f.col)

    def is_formula(self, f: Found) -> bool:
        return (f.row, f.col) in self.wb.sheets[f.sheet].formulas

    def formula_text(self, f: Found) -> str | None:
        return self.wb.sheets[f.sheet].formulas.get((f.row, f.col))

    def refs_of(self, f: Found) -> list:
        t = self.formula_text(f)
        return formula.cell_refs(self.wb, f.sheet, t) if t else []

    def error_reason(self, v: XlErr, where: str) -> str:
        """', from Numerical!F57, where Mass after Burnout (B8) is empty, so it divides by
        zero' -- the origin of an error value and its likely reason."""
        origin = v.origin or where
        out = "" if origin == where else f", from {origin}"
        sheet, _, ref = origin.partition("!")
        if sheet not in self.wb.sheets:
            return out
        from ..engine.address import parse_ref
        try:
            r, c = parse_ref(ref)
        except ValueError:
            return out
        text = self.wb.sheets[sheet].formulas.get((r, c))
        if not text:
            return out
        why = []
        for (s, rr, cc) in formula.cell_refs(self.wb, sheet, text):
            pv = self.ev.get(s, rr, cc)
            label, _ = self.labels.label_for(s, rr, cc)
            name = f"{label} ({formula.where(s, rr, cc) if s != sheet else formula.where(s, rr, cc).split('!')[1]})" \
                if label else formula.where(s, rr, cc)
            if pv is None and str(v) == "#DIV/0!":
                why.append(f"{name} is empty")
            elif is_num(pv) and pv == 0 and str(v) == "#DIV/0!":
                why.append(f"{name} is 0")
            elif isinstance(pv, str) and str(v) == "#VALUE!":
                why.append(f"{name} holds the text {pv[:20]!r}")
        if why:
            verb = {"#DIV/0!": "divides by zero", "#VALUE!": "computes with text"}.get(str(v),
                                                                                       "fails")
            out += f", where {' and '.join(why[:2])}, so {ref} {verb}"
        elif str(v) == "#NUM!":
            out += f" ({ref}: a number out of range, e.g. the square root or log of a negative)"
        return out

    def check_value(self, part: str, title: str, label: str, f: Found | None, expected,
                    unit: str, *, weight: float = 1.0, category: str | None = None,
                    diagnoses=(), must_be_formula: bool = True, looked_for: str = "") -> Check:
        """One value cell against its expected value: found, a formula, and equal."""
        rep = self.report
        name = f"{title}: {label}"
        category = category or part
        kw = dict(category=category, part=part, weight=weight)
        exp_text = f"expected {fmt(expected, unit)}"
        if f is None:
            msg = f"{label}: not found ({looked_for or 'looked for its defined name and label'})"
            return rep.add(name, None, None, expected, None, False, msg + ".",
                           student_message=msg + ".", **kw)
        self.claimed.add((f.sheet, f.row, f.col))
        found = self.value(f)
        head = f"{label} ({f.where})"
        if isinstance(found, XlErr):
            why = self.error_reason(found, f.where)
            return rep.add(name, f.sheet, f.ref, expected, found, False,
                           f"{head} is {found}{why}; {exp_text}.",
                           student_message=f"{head} is {found}{why}.", **kw)
        if must_be_formula and not self.is_formula(f) and found is None:
            return rep.add(name, f.sheet, f.ref, expected, None, False,
                           f"{head} is empty: not programmed yet; {exp_text}.",
                           student_message=f"{head} is empty: not programmed yet.", **kw)
        if must_be_formula and not self.is_formula(f):
            ok = self.tol.close(found, expected)
            return rep.add(name, f.sheet, f.ref, expected, found, False,
                           f"{head} is a typed number ({fmt(found)}), not a formula: hard-coded"
                           + ("" if ok else f"; {exp_text}") + ".",
                           student_message=f"{head} is a typed number ({fmt(found)}), not a "
                           "formula: hard-coded.", diagnosis="hard-coded", **kw)
        if self.tol.close(found, expected):
            return rep.add(name, f.sheet, f.ref, expected, found, True,
                           f"{head} = {fmt(found, unit)}", **kw)
        msg = f"{head} is {fmt(found)}; {exp_text}."
        from .diagnose import diagnose_value
        why, hint = diagnose_value(found, expected, unit,
                                   diagnoses() if callable(diagnoses) else diagnoses)
        return rep.add(name, f.sheet, f.ref, expected, found, False,
                       msg + (" " + why if why else ""),
                       student_message=f"{head} is {fmt(found)}, which is not right."
                       + (" " + hint if hint else ""), diagnosis=why or None, **kw)

    def follow(self, part: str, title: str, label: str, judged_by: Check | None,
               weight: float, what: str) -> Check:
        """A check of something the team did not lay out as its own cell (a mass column, a
        max-speed cell): it takes the verdict of the check of what it feeds."""
        ok = bool(judged_by and judged_by.passed)
        by = judged_by.name.split(": ", 1)[-1] if judged_by else "the table"
        c = self.report.add(f"{title}: {label}", None, None, None, None, ok,
                            f"no {what} of its own; judged by {by}"
                            + (" (passed)" if ok else " (failed)"),
                            category=part, part=part, weight=weight)
        c.downstream = True
        return c


def link(owner: Check, chk: Check, text: str) -> None:
    """Mark ``chk`` as wrong only because of ``owner``; ``text`` names it in owner's summary."""
    chk.downstream = True
    chk._owner = owner
    owner.__dict__.setdefault("_deps", []).append(text)


def _cell_words(program, x, y) -> str:
    """What cell ``y``, read by ``x``, is in words: the label beside it, else the heading of
    its column with its row against x's ("Speed (m/s), the previous row")."""
    from .derive import label_of
    text = label_of(program, y)
    head = _heading(program, y)
    row = {0: ", this row", 1: ", the previous row"}.get(x[1] - y[1], "") \
        if x[0] == y[0] else ""
    if text:             # a table's first row: its label is its column's heading
        return text[:40] + (row if head and text.strip()[:40] == head.strip()[:40] else "")
    return head + row if head else ""


def _range_words(program, sheet, r1, c1, r2, c2) -> str:
    """A range a wrong formula reads, in words: the heading of the column it is part of, and
    the formula of its first formula cell where its cells are computed ("Accel (m/s2),
    =D21/E21, ..."), else ""."""
    head = _heading(program, (sheet, r1, c1)) if c1 == c2 else ""
    for r in range(r1, min(r2, r1 + 200) + 1):
        for c in range(c1, min(c2, c1 + 200) + 1):
            text = program.formula((sheet, r, c))
            if text:
                return (f"{head}, " if head else "") + text[:40] + \
                    (", ..." if (r, c) != (r2, c2) else "")
    return head


def _heading(program, cell) -> str:
    """The text above a column's cell, past the column's formulas and numbers and up to two
    blank rows (a header over a units row or a spacer), else ""."""
    sheet, r, c = cell
    gap = 0
    for up in range(r - 1, max(0, r - 2000), -1):
        v = program.constant((sheet, up, c))
        if isinstance(v, str) and v.strip():
            return v.strip()[:40]
        gap = gap + 1 if v is None and not program.is_formula((sheet, up, c)) else 0
        if gap > 2:
            return ""                   # a gap of three rows: no heading of this column
    return ""


def hidden_source(ctx, x) -> str:
    """Words for a typed result ``x`` whose numbers sit where the file hides them: " (read
    from the hidden sheet 'Key')", " (read from the hidden column Z of 'FM')", else ""."""
    if x is None:
        return ""
    where = hidden_places(ctx, ctx.program.precedents([x]) | {x})
    return f" (read from {where})" if where else ""


def hidden_places(ctx, cells) -> str:
    """Where the file hides any of ``cells``: its hidden (or very hidden) sheets, and the
    hidden columns and rows of the sheets it shows, in words ("" where none is hidden)."""
    from ..engine.address import col_letter
    hidden = getattr(ctx.wb, "hidden", None) or {}
    sheets = sorted({y[0] for y in cells if y[0] in hidden})
    out = []
    if sheets:
        state = "very hidden" if any(hidden[t] == "veryHidden" for t in sheets) else "hidden"
        out.append(f"the {state} sheet " + ", ".join(f"'{t}'" for t in sheets))
    for title in sorted({y[0] for y in cells} - set(sheets)):
        sd = ctx.wb.sheets.get(title)
        cols = sorted({c for t, r, c in cells if t == title and c in getattr(
            sd, "hidden_cols", ())})
        rows = sorted({r for t, r, c in cells if t == title and r in getattr(
            sd, "hidden_rows", ())})
        for what, items in (("column", [col_letter(c) for c in cols]),
                            ("row", [str(r) for r in rows])):
            if items:
                shown = ", ".join(items[:4]) + (" ..." if len(items) > 4 else "")
                out.append(f"the hidden {what}{'s' if len(items) > 1 else ''} {shown} of "
                           f"'{title}'")
    return " and ".join(out)


def uncredit(report: Report, part: str, reason: str) -> None:
    """A part whose answers are typed, not its program's: every check of ``part`` that
    passed fails as downstream of that, with ``reason`` in words; it earns nothing."""
    for c in report.checks:
        if c.part == part and c.passed and c.weight > 0:
            c.passed = False
            c.downstream = True
            c.message = c.student_message = f"not credited: {reason}."


#: the words spell_out adds before a formula (and knows a message by)
_SPELLED = "Its formula is"


def spell_out(ctx) -> None:
    """A wrong cell no usual mistake explains: its formula in words, with the label of each
    cell it reads, so that the student sees what it computes from what ("=B12/B15, over B12
    (Impulse), B15 (Delay time)"). Cells past the first six are counted, not listed."""
    from ..engine.address import cell_ref, parse_ref
    program = ctx.program
    roots = {}
    for c in ctx.report.checks:
        if not c.passed and not c.downstream and c.sheet and c.cell:
            try:
                roots[(c.sheet,) + parse_ref(c.cell)] = c
            except ValueError:
                continue
    for x, c in roots.items():          # one that reads another wrong cell is wrong by it
        owner = next((roots[y] for y in program.reads(x) if y in roots and y != x), None)
        if owner is not None and not owner.downstream and c.diagnosis is None:
            link(owner, c, f"{c.name.split(': ', 1)[-1]} ({c.sheet}!{c.cell})")
    for x, c in roots.items():
        if c.downstream or c.diagnosis:
            continue
        text = (program.formula(x) or "").lstrip("=")
        if not text or _SPELLED in c.message:
            continue
        reads = []
        for sh, a, b, e, f in program.areas(x):
            ref = cell_ref(a, b) if (a, b) == (e, f) else f"{cell_ref(a, b)}:{cell_ref(e, f)}"
            where = ref if sh == x[0] else f"{sh}!{ref}"
            label = _cell_words(program, x, (sh, a, b)) if (a, b) == (e, f) else \
                _range_words(program, sh, a, b, e, f)
            reads.append(f"{where} ({label})" if label else where)
        shown = list(dict.fromkeys(reads))
        more = f" and {len(shown) - 6} more" if len(shown) > 6 else ""
        words = f" {_SPELLED} ={text[:120]}" + ("..." if len(text) > 120 else "")
        if shown:
            words += ", over " + ", ".join(shown[:6]) + more
        c.message = c.message.rstrip() + words + "."
        if c.student_message:
            c.student_message = c.student_message.rstrip() + words + "."


def finish(report: Report) -> None:
    """Turn each root cause's list of dependents into its one summary line."""
    for c in report.checks:
        deps = c.__dict__.pop("_deps", None)
        c.__dict__.pop("_owner", None)
        if deps:
            deps = list(dict.fromkeys(deps))
            shown = deps[:6]
            more = f" and {len(deps) - 6} more" if len(deps) > 6 else ""
            c.dependents = "Wrong only because of it: " + ", ".join(shown) + more + "."


def report_sheets(wb) -> set:
    """The builder's own report sheets of ``wb``: a sheet named as one whose A1 holds its
    title (sheets/runs.py, sheets/flights_sheet.py)."""
    from ..sheets.layout import FLIGHTS_HEADING, FLIGHTS_TITLE, RUNS_HEADING, RUNS_TITLE
    out = set()
    for title, heading in ((FLIGHTS_TITLE, FLIGHTS_HEADING), (RUNS_TITLE, RUNS_HEADING)):
        sd = wb.sheets.get(title)
        if sd is not None and sd.constants.get((1, 1)) == heading:
            out.add(title)
    return out


def spans_lines(program, sh, r1, c1, r2, c2) -> str:
    """Words for a range of two or more long lines (columns of 5 rows or more, or rows of 5
    columns or more), with the heading of each ("spans 2 columns, Thrust Time (sec) and
    Coast Time (sec)"), else ""."""
    from ..engine.address import cell_name
    from .derive import label_of
    if c2 > c1 and r2 - r1 >= 4:
        heads = [_heading(program, (sh, r1, c)) or cell_name(sh, r1, c).split("!")[1]
                 for c in range(c1, min(c2, c1 + 5) + 1)]
        what = "columns"
    elif r2 > r1 and c2 - c1 >= 4:
        heads = [label_of(program, (sh, r, c1)) or cell_name(sh, r, c1).split("!")[1]
                 for r in range(r1, min(r2, r1 + 5) + 1)]
        what = "rows"
    else:
        return ""
    return (f"({cell_name(sh, r1, c1).split('!')[1]}:{cell_name(sh, r2, c2).split('!')[1]}) "
            f"spans {len(heads)} {what}, " + ", ".join(heads[:-1]) + " and " + heads[-1])

