"""Which statistic a Field Log cell computes over the launches it reads: by its value (over
all its numbers, over the typed ones alone, over each column or row on its own), then by its
function's name; and the paper's value of each statistic."""

from __future__ import annotations

import math
import re
import statistics

from ...model.fieldlog import statistics_of
from ...engine.address import cell_name
from ..report import fmt, is_num
from ..roles import label_of
from .fieldlog_cells import leading_number, line_groups


def statistic_kind(program, v, data, x=None, text_as_zero=None, parses=None):
    """The statistic ("mean", "stdev", "count" ...) value ``v`` is of the numbers of
    ``data``; with the statistic's cell ``x``, by its function where no value matches (a
    cell that AVERAGEA or STDEVA makes count text as 0 is added to ``text_as_zero``, one
    that parses the flags in its own formula to ``parses``)."""
    nums = [float(n) for n in (program.value(y) for y in data) if is_num(n)]
    # ... or over the typed launches alone, where helper columns of the same rows are read
    # too (an SD as SQRT(SUM(dev^2)/(COUNT(x)-1)) reads the squared deviations and x)
    typed = [float(n) for y in data if not program.is_formula(y)
             for n in [program.value(y)] if is_num(n)]
    # ... or over the flags parsed inside the statistic's own formula (AVERAGE(IF(ISNUMBER(x),
    # x, VALUE(LEFT(x, 2)))) as an array formula): "82 C" counted as 82
    parsed = [float(n) if is_num(n) else leading_number(n) for n in
              (program.value(y) for y in data) if is_num(n) or isinstance(n, str)]
    parsed = [n for n in parsed if n is not None]
    groups = [nums] + ([typed] if len(typed) < len(nums) else []) + \
        line_groups(program, data, len(nums)) + ([parsed] if len(parsed) > len(nums) else [])
    for values in groups:
        for kind, s in statistics_of(values).items():
            if abs(s - v) <= 1e-9 * max(1.0, abs(s)):
                if values is parsed and parses is not None and x is not None:
                    parses.add(x)          # the statistic reads "82 C" as 82 itself
                return kind
    for values in groups:          # an SD over sqrt(n): the standard error of the mean
        if len(values) > 1 and abs(statistics.stdev(values) / math.sqrt(len(values)) - v) <= \
                1e-9 * max(1.0, abs(v)):
            return "sem"
    if x is None:
        return None
    text = (program.formula(x) or "").upper()
    words = (label_of(program, x) or "").lower()
    for fn, f in (("MEDIAN(", statistics.median), ("GEOMEAN(", statistics.geometric_mean),
                  ("HARMEAN(", statistics.harmonic_mean), ("MODE", statistics.mode),
                  ("TRIMMEAN(", None)):
        if nums and min(nums) > 0 and fn in text and (
                f is None or abs(f(nums) - v) <= 1e-9 * max(1.0, abs(v))):
            # a median (a geometric mean) where the label asks for the mean is the mean,
            # computed wrongly
            return "mean" if "mean" in words or "average" in words else None
    if nums and "AVEDEV(" in text and abs(avedev(nums) - v) <= 1e-9 * max(1.0, abs(v)):
        # the mean absolute deviation where the label asks for the SD: the SD, wrongly
        return "stdev" if any(w in words for w in ("sd", "dev", "std", "sigma")) else None
    if any(fn + "(" in text for fn in ("AVERAGEA", "STDEVA", "STDEVPA", "VARA", "VARPA")):
        # AVERAGEA and STDEVA count a text cell ("82 C") as 0
        zeros = [float(n) if is_num(n) else 0.0 for n in
                 (program.value(y) for y in data) if is_num(n) or isinstance(n, str)]
        for kind, s in statistics_of(zeros).items():
            if abs(s - v) <= 1e-9 * max(1.0, abs(s)):
                if text_as_zero is not None:
                    text_as_zero.add(x)
                return kind
    if "SUM(" in text and re.search(r"/\s*\(?\s*(COUNTA?\(|\d+\s*$)", text):
        return "mean"      # SUM(x)/COUNT(x) or SUM(x)/27 by hand, whatever it counts
    if "MIN(" in text and "MAX(" in text and re.search(r"/\s*2\s*$", text) and any(
            w in _row_label(program, x).lower() for w in ("mean", "average", "avg")):
        return "mean"      # (MIN + MAX)/2 beside a mean's label: the midrange
    named = [kind for fn, kind in (("STDEV.P", "pstdev"), ("STDEVP", "pstdev"),
                                   ("STDEV", "stdev"), ("AVERAGE", "mean"),
                                   ("COUNT", "count"), ("MIN", "minimum"),
                                   ("MAX", "maximum")) if fn + "(" in text]
    if len(set(named)) > 1 and set(named) != {"pstdev", "stdev"}:
        return None          # MAX(...) - MIN(...): a range, none of these statistics
    return named[0] if named else None


def _row_label(program, x) -> str:
    """The nearest text left of ``x`` on its row (within six cells), else its label."""
    sheet, r, c = x
    for cc in range(c - 1, max(0, c - 7), -1):
        v = program.constant((sheet, r, cc))
        if isinstance(v, str) and v.strip():
            return v
    return label_of(program, x) or ""


def paper_stat(stats, want) -> float:
    """Statistic ``want`` of a column's ColumnStats; the population SD (a helper beside the
    sample SD, STDEV.P x SQRT(n/(n-1))) from the sample SD."""
    if want == "pstdev":
        n = stats.count
        return stats.stdev * math.sqrt((n - 1) / n) if n > 1 else math.nan
    return getattr(stats, want)


def frozen(program, x, data) -> bool:
    """Whether statistic ``x`` keeps its value when every launch value it reads moves
    (each x 1.1 + 1): a number typed in a formula that only seems to read the log."""
    new = {y: float(program.value(y)) * 1.1 + 1.0 for y in data if is_num(program.value(y))}
    if len(new) < 3 or not is_num(program.value(x)):
        return False
    vals = program.rerun({y: v for y, v in new.items() if not program.is_formula(y)},
                         {y: v for y, v in new.items() if program.is_formula(y)}, want=[x])
    return vals.get(x) == program.value(x)


def typed_statistic(ctx, want, unmoved=()):
    """A number typed for a statistic, as a formula that reads no cell (=97.67), in a
    cell labelled as one, or one of the ``unmoved`` formulas (statistics that keep their
    value when the launches move: =97.67+0*SUM(D4:D30)), that shows the paper's value
    ``want`` to its digits and that no formula reads (a launch's own value is data); None."""
    from ..byvalue import shown_equal, typed_numbers_of
    if not is_num(want):
        return None
    program = ctx.program
    for x in unmoved:
        v = program.value(x)
        if is_num(v) and shown_equal(float(v), float(want)):
            return x
    for x, v in typed_numbers_of(ctx):
        if not is_num(v) or not shown_equal(float(v), float(want)) or program.readers([x]):
            continue
        words = (label_of(program, x) or "").lower()
        if program.is_formula(x) or any(w in words for w in (
                "mean", "average", "sd", "std", "dev", "mittel", "moyenne", "media")):
            return x
    return None


def typed_text(program, typed) -> str:
    """The words a missing statistic's message adds for the cell typed in its place."""
    if typed is None:
        return ""
    if program.reads(typed):
        return (f" {cell_name(*typed)} holds {fmt(program.value(typed))}, a number typed in "
                f"its formula ({(program.formula(typed) or '')[:60]}) that does not move with "
                "the launches it reads: hard-coded, not computed.")
    return (f" {cell_name(*typed)} holds {fmt(program.value(typed))} typed, a number that "
            "reads no launch: hard-coded, not computed.")


def usual_mistakes(what: str, want: str, known: list, expected, flagged: int = 0) -> list:
    """(text, value) of the usual mistakes behind a wrong statistic ``want`` of the launches'
    ``what`` (apogee, thrust time) over Table 1's values ``known``: the median for the mean,
    a population SD or a variance for the sample SD, and the statistic rounded; ``flagged``:
    how many of the launches Table 1 prints with a flag ("82 C")."""
    out = []
    if want == "mean" and known and 0 < flagged < len(known):
        out.append((f"The {what} mean divides the sum of all {len(known)} launches by a COUNT "
                    f"that skips the {flagged} launches typed with a flag as text: COUNT counts "
                    f"numbers only, so n is {len(known) - flagged}; the sum and the count must "
                    "cover the same launches.", math.fsum(known) / (len(known) - flagged)))
    if want == "mean" and known:
        out.append((f"The cell labelled as the mean computes the MEDIAN of the {what}s, not "
                    "their AVERAGE.", statistics.median(known)))
        out.append((f"The cell labelled as the mean computes the MODE (the most frequent "
                    f"value) of the {what}s, not their AVERAGE.", statistics.mode(known)))
        out += [(f"The cell labelled as the mean is TRIMMEAN(..., {share:g}), which drops the "
                 f"extreme launches: the mean is the AVERAGE of all of them.",
                 trimmean(known, share)) for share in (0.1, 0.2, 0.25, 0.3, 0.4, 0.5)]
        if min(known) > 0:
            out.append((f"The cell labelled as the mean computes the GEOMEAN, the geometric "
                        f"mean, of the {what}s, not their AVERAGE (the arithmetic mean).",
                        statistics.geometric_mean(known)))
            out.append((f"The cell labelled as the mean computes the HARMEAN, the harmonic "
                        f"mean, of the {what}s, not their AVERAGE (the arithmetic mean).",
                        statistics.harmonic_mean(known)))
        out.append((f"The {what} mean is (MIN + MAX)/2, the midrange, not the AVERAGE of "
                    "the launches.", (min(known) + max(known)) / 2))
        out.append((f"The {what} mean divides the sum by COUNTA over a range that takes in a "
                    "text cell (the column's header): COUNTA counts text too, so n is one too "
                    "many; AVERAGE, or SUM over COUNT, counts the numbers only.",
                    math.fsum(known) / (len(known) + 1)))
    if want == "stdev" and len(known) > 1:
        out.append((f"The {what} SD is AVEDEV, the mean absolute deviation, not the sample "
                    "standard deviation (STDEV.S).", avedev(known)))
        out += [("The field log uses the population standard deviation (STDEV.P) where the "
                 "sample standard deviation (STDEV, STDEV.S) is asked.",
                 statistics.pstdev(known)),
                (f"The {what} SD is the sample variance (VAR.S), the SD squared: the SD is "
                 "its square root, SQRT(VAR.S(...)) or STDEV.S.", statistics.variance(known)),
                (f"The {what} SD is the population variance (VAR.P), the population SD "
                 "squared: the sample SD STDEV.S is asked.", statistics.pvariance(known)),
                (f"The {what} SD is divided by the square root of n: that is the standard "
                 "error of the mean, not the sample SD (STDEV.S).",
                 statistics.stdev(known) / math.sqrt(len(known)))]
    if is_num(expected):
        for n in (0, 1, 2):
            if round(expected, n) != expected:
                out.append((f"The {what} {'mean' if want == 'mean' else 'statistic'} is "
                            f"rounded to {n} decimal{'' if n == 1 else 's'} (ROUND): keep "
                            "every digit, and let the cell's format round what it shows.",
                            round(expected, n)))
    return out



def range_past_log(program, x, data) -> str:
    """Why statistic ``x`` is wrong where a range it reads runs past the launches ``data``
    and takes in a number that is no launch (the COUNT under the log): the words, or ""."""
    from .. import trees as T
    from ..context import spans_lines
    tree = program.tree(x) if program.is_formula(x) else None
    if tree is None or not data:
        return ""
    mine = set(data)
    for sh, r1, c1, r2, c2 in T.ranges(tree):
        if (r2 - r1 + 1) * (c2 - c1 + 1) > 10_000:
            continue
        wide = spans_lines(program, sh, r1, c1, r2, c2)
        if wide:
            return (f"The range of {cell_name(*x)} {wide}: a statistic of one column reads "
                    "that column alone.")
        cells = [(sh, r, c) for r in range(r1, r2 + 1) for c in range(c1, c2 + 1)]
        inside = [y for y in cells if y not in mine]
        extra = [y for y in inside if is_num(program.value(y))]
        if extra and len(inside) <= 2 and any(y in mine for y in cells):
            y = extra[0]
            what = program.formula(y) or "typed"
            return (f"The range of {cell_name(*x)} runs past the last launch and takes in "
                    f"{cell_name(*y)} ({what}, {fmt(program.value(y))}), which is not a "
                    "launch: the range is one row too long.")
    return ""


def misses_text(program, what, x, data, values, paper, missing, shown=str) -> str:
    """The words for statistic ``x`` over ``data`` that reads fewer launches than Table 1's
    (``values`` of ``paper``, ``missing`` a Counter of those it lacks; ``shown(n)``: launch n
    as Table 1 prints it, "15 (91 S)"): a launch typed as text ("103", which AVERAGE skips),
    a launch whose cell of a line of all 27 holds no number (a flag the parsing missed), else
    a range that misses it."""
    known = [v for v in paper if v is not None]
    for y in data:
        v = program.value(y)
        try:
            n = float(v.strip()) if isinstance(v, str) else None
        except ValueError:
            n = None
        if n is not None and n in missing:
            i = next((i + 1 for i, w in enumerate(paper) if w == n), None)
            return (f"launch {i}'s {what} ({cell_name(*y)}) is the text '{v}', not a number: "
                    f"AVERAGE and STDEV skip text, so the {what} statistics ({cell_name(*x)}) "
                    f"read {len(values)} launches, not {len(known)}; type it as a number")
    if len(data) == len(paper):           # one cell a launch: the one without a number
        holes = [(i, y) for i, (y, w) in enumerate(zip(data, paper)) if w is not None and
                 w in missing and not is_num(program.value(y))]
        if holes:
            i, y = holes[0]
            v = program.value(y)
            held = "is empty" if v is None or v == "" else f"holds {v!r}, not a number"
            return (f"the {what} statistics ({cell_name(*x)}) read {len(values)} launches, "
                    f"not {len(known)}: launch {shown(i + 1)} is left out, its cell "
                    f"{cell_name(*y)} {held} (its value or flag is not parsed to a number)")
    seq = [i + 1 for i, v in enumerate(paper) if v is not None and v in missing][-1:]
    where = f"launch {seq[0]}" if seq else "a launch"
    return (f"the {what} statistics ({cell_name(*x)}) read {len(values)} launches, not "
            f"{len(known)}: the range misses {where} ({fmt(list(missing)[0])}), missing from "
            "the range")


#: the functions of each statistic, as a team writes them
_FUNCTIONS = {"mean": ("AVERAGE",), "stdev": ("STDEV", "STDEV.S")}


def comma_for_colon(program, stat: str, launch_values) -> str:
    """Words for a statistic ``stat`` written over a list of cells of the launches
    (AVERAGE(B7,AB7): a comma for the colon of B7:AB7), else ""."""
    from ...engine.address import cell_ref
    from .. import trees as T
    wanted = _FUNCTIONS.get(stat, ())
    known = set(launch_values)
    for sheet, cs in program.cells.items():
        shapes = program.shape_keys.get(sheet) or {}
        seen = set()
        for r, c in cs:
            x = (sheet, r, c)
            sid = shapes.get((r, c))
            if sid is not None and sid in seen:
                continue             # a filled-down column: its first cell tells its form
            seen.add(sid)
            t = program.tree(x) if program.is_formula(x) else None
            if t is None or t[0] != "fn" or t[1].upper().split("_XLFN.")[-1] not in wanted or \
                    len(t[2]) < 2 or len(t[2]) > 4 or not all(T.is_cell(a) for a in t[2]):
                continue
            cells = [T.cell_of(a) for a in t[2]]
            if all(is_num(v := program.value(y)) and float(v) in known for y in cells):
                a, b = cells[0], cells[-1]
                ends = [float(program.value(a)), float(program.value(b))] == \
                    [launch_values[0], launch_values[-1]]
                return (f" {cell_name(*x)} ({program.formula(x)}) reads {len(cells)} cells, "
                        f"not the range between them: a comma where the range needs a colon "
                        f"({cell_ref(a[1], a[2])}:{cell_ref(b[1], b[2])}), so it takes only "
                        + ("the first and last launches." if ends else
                           f"{len(cells)} launches."))
    return ""


def avedev(xs) -> float:
    """Excel's AVEDEV: the mean of the absolute deviations from the mean."""
    m = math.fsum(xs) / len(xs)
    return math.fsum(abs(x - m) for x in xs) / len(xs)


def trimmean(xs, share: float) -> float:
    """Excel's TRIMMEAN(xs, share): the mean without floor(n x share / 2) values at each end."""
    k = int(len(xs) * share / 2 + 1e-12)
    kept = sorted(xs)[k:len(xs) - k]
    return math.fsum(kept) / len(kept)
