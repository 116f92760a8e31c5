"""Field Log part (Table 1): the statistics the paper reports, found by what they compute.

A statistic is a formula that reads a line of launch data: the numbers it reads are matched
with Table 1's columns (in any layout, transposed, in blocks), and what it computes over them
says which statistic it is (a count, a mean, a sample or population SD, a minimum, a
maximum). Required are the statistics the paper reports: the mean and sample SD of the
apogee and of the thrust time; any other statistic present is checked too. Each is judged
against Table 1 as the paper prints it (27 launches, the flagged values 82 C and 91 S counted
as numbers), so a launch left out of the range, a flagged value typed as text (which AVERAGE
skips), a range one row too long, a data-entry error or a population SD is named. A statistic
the paper does not report may keep or drop the launches Table 1 flags with a letter (11.9 P),
so long as each column's statistics do the same; a note says which. A statistic in line with
one column, or under its name in a summary block, that reads another is over the wrong one.
"""

from __future__ import annotations

from collections import Counter

from ...engine.address import cell_name, cell_ref
from ...model.fieldlog import COLUMNS, column_stats, field_log_stats, read_field_log
from .. import rubric
from .fieldlog_cells import (column_named, conditional_cells, launch_cells, leading_number,
                             parsed_from, read_size, wide_cells)
from .fieldlog_kinds import (comma_for_colon, frozen, misses_text, paper_stat, range_past_log,
                             statistic_kind, typed_statistic, typed_text, usual_mistakes)
from .. import trees as T
from ..context import uncredit
from ..locate import Found
from ..report import fmt, is_num
from ..roles import label_of

PART = "fieldlog"
TITLE = "Field Log"
#: the statistics the paper reports: (column key, statistic)
REQUIRED = (("apogee_m", "mean"), ("apogee_m", "stdev"), ("thrust_time_s", "mean"),
            ("thrust_time_s", "stdev"))
REQUIRED_KEYS = {k for k, _ in REQUIRED}
STAT_NAMES = {"count": "count", "mean": "mean", "stdev": "sample SD",
              "pstdev": "population SD", "minimum": "minimum", "maximum": "maximum",
              "variance": "sample variance", "pvariance": "population variance",
              "sem": "standard error"}
LABELS = {k: lab for k, lab, _ in COLUMNS}
#: a variance where an SD is asked: the square root left out
VARIANCES = ("variance", "pvariance")
UNITS = {k: u for k, _, u in COLUMNS}


class FieldLog:
    def __init__(self, ctx, base):
        self.ctx, self.program, self.rep = ctx, ctx.program, ctx.report
        launches = read_field_log()
        self.paper = {k: [ln.values[k] for ln in launches] for k, _, _ in COLUMNS}
        #: column key -> {launch number: the value Table 1 prints with a letter after it}
        #: ("82 C", "11.9 P"; "?" and "n/a" are unknowns, not flags)
        self.flagged = {k: {ln.sequence: ln.values[k] for ln in launches
                            if ln.values[k] is not None and ln.flags[k].isalpha()}
                        for k, _, _ in COLUMNS}
        self.flag_text = {k: {ln.sequence: ln.flags[k] for ln in launches} for k, _, _ in COLUMNS}
        self.coverage_seen: dict = {}   #: column key -> {coverage: [statistic label]}
        self.paper_stats = field_log_stats()
        self.W = rubric.FIELDLOG_CHECKS["statistic"]
        self.headings: dict = {}        #: statistic cell -> the heading that names its column
        #: statistics that keep their launches by a condition on a column beside them
        self.conditional: set = set()
        self.scale: dict = {}          #: statistic -> factor of the unit its launches are in
        #: statistics (AVERAGEA, STDEVA) that count the launches typed as text as 0
        self.text_as_zero: set = set()
        self.parses_flags: set = set()    #: statistics that read "82 C" as 82 themselves

    def add(self, *args, **kw):
        kw.setdefault("category", PART)
        kw.setdefault("part", PART)
        kw.setdefault("weight", self.W)
        return self.rep.add(*args, **kw)

    def candidates(self) -> list:
        """(cell, column key, data cells) of each formula that reads a line of launch data."""
        prog = self.program
        skip = set(self.ctx.claimed).union(*[t.all_cells() for t in self.ctx.tables_found()])
        out = []
        for x in wide_cells(prog, self.ctx.report_sheets):
            if x in skip or read_size(prog, x) < 10:
                continue
            reads = prog.reads(x)
            if len(reads) < 10:
                continue
            data = [y for y in reads if y not in skip]
            # a statistic written out by hand (SUM(x)/n, an SD over the mean's cell)
            # also reads the other statistics of the same launches: those are not data
            # (and a range it reads twice is one set of launches)
            inside = set(data)
            data = [y for y in dict.fromkeys(data) if not (
                prog.is_formula(y) and len(inside.intersection(prog.reads(y))) >= 10)]
            # ... and a count or mean of another column of the same launches
            # (SUM(C5:C31)/F1, F1 = COUNT(B5:B31)) is not a launch either
            over = [y for y in data if prog.is_formula(y) and len(prog.reads(y)) >= 10]
            if over and len(over) <= 3 and len(data) - len(over) >= 10:
                data = [y for y in data if y not in over]
            kept = conditional_cells(prog, x)
            if len(kept) >= 10:      # the rows a condition keeps: one quantity of a
                data = kept          # long-format log, the launches marked for use
                self.conditional.add(x)
            key = self.column_of(data)
            if key is None:          # SQRT(SUM(dev^2)/(n-1)) over a helper column
                helpers, data = data, launch_cells(prog, data) or data
                key = self.column_of(data)
                if key is not None and helpers is not data:
                    self.scale_of(x, helpers, data)
            if key is not None:
                out.append((x, key, data))
        return out

    def scale_of(self, x, helpers, data) -> None:
        """Where each helper is its launch's value times one factor (the apogee in feet,
        =D4/0.3048), statistic x is in that unit: kept in ``self.scale`` (x -> factor)."""
        pairs = [(self.program.value(h), self.program.value(y)) for h, y in zip(helpers, data)]
        ratios = {round(a / b, 9) for a, b in pairs if is_num(a) and is_num(b) and b}
        if len(ratios) == 1 and abs(next(iter(ratios)) - 1) > 1e-6:
            self.scale[x] = next(iter(ratios))

    def column_of(self, data):
        vals = Counter(v for v in (self.program.value(y) for y in data) if is_num(v))
        texts = [leading_number(self.program.value(y)) for y in data
                 if isinstance(self.program.value(y), str)]
        vals.update(v for v in texts if v is not None)
        best = None
        for key, col in self.paper.items():
            known = Counter(v for v in col if v is not None)
            hit = sum((vals & known).values())
            share = hit / max(1, sum(known.values()))
            if share >= 0.6 and (best is None or share > best[0]):
                best = (share, key)
        return best[1] if best else None

    def run(self) -> None:
        self.typed_stats = []            #: statistics typed in: the log earns nothing
        cands = self.candidates()
        found: dict = {}
        picked = set()           #: statistics over the launches a condition keeps
        misplaced = []
        for x, key, data in sorted(cands):
            kind, chosen = self.kind_of(x, data), x in self.conditional
            if kind is None:
                kept = self.without_flagged(x, key, data)
                kind = self.kind_of(x, kept) if kept else None
                data, chosen = (kept, True) if kind is not None else (data, False)
            if kind is None:
                continue
            if chosen:
                picked.add(x)
            elif found.get((key, kind), (None,))[0] in picked:
                del found[(key, kind)]     # a statistic of every launch beside one of some
            label = self.row_label_key(x)
            # a count of the launches ("n =") is the log's, wherever it sits: only a label
            # that names a column ties it to one
            line = label if label is not None or kind == "count" else self.line_key(x)
            if line is not None and line != key:
                misplaced.append((x, key, kind, line, data))
                continue
            found.setdefault((key, kind), (x, data))
        if not cands:
            self.add(f"{TITLE}: launch data", None, None, None, None, False,
                     "no statistics of Table 1 found: looked on every sheet for formulas that "
                     "read a line of the launches' data (apogees, thrust times, ...); typed "
                     "numbers are not statistics.")
            for key, stat in REQUIRED:
                typed = typed_statistic(self.ctx, getattr(self.paper_stats[key], stat))
                c = self.add(f"{TITLE}: {LABELS[key]} {STAT_NAMES[stat]}", None, None, None,
                             None, False, "not checked: no statistics found."
                             + typed_text(self.program, typed))
                c.downstream = typed is None
            return
        self.data_check(found)
        required = set(REQUIRED)
        has_sample = {k for (k, s) in found if s == "stdev"}
        for (key, kind), (x, data) in sorted(found.items()):
            want = kind
            if kind in VARIANCES:
                if key in has_sample:
                    continue                   # a variance beside the SD: not a statistic asked
                want = "stdev"                 # the SD asked, squared
                required.discard((key, "stdev"))
            if kind == "sem" and key in has_sample:
                continue                       # a standard error beside the SD: an extra
            if kind in ("pstdev", "sem") and key not in has_sample:
                want = "stdev"                 # the only SD: the sample SD was asked for
                required.discard((key, "stdev"))
            required.discard((key, want))
            self.stat_check(key, want, kind, x, data)
        for x, key, kind, line, data in misplaced:
            if (line, kind) in found:
                continue
            found[(line, kind)] = (x, data)
            required.discard((line, kind))
            self.wrong_column(x, key, kind, line, data)
        self.flag_notes()
        typed = self.typed_stats
        still = [x for x, _, data in cands if frozen(self.program, x, data)] if required else []
        for key, stat in sorted(required):
            want = getattr(self.paper_stats[key], stat)
            y = typed_statistic(self.ctx, want, still)
            c = self.add(f"{TITLE}: {LABELS[key]} {STAT_NAMES[stat]}", None, None, want, None,
                         False, f"{LABELS[key]} {STAT_NAMES[stat]}: not found (looked for a "
                         f"formula computing it over the {LABELS[key].lower()} of the "
                         "launches)." + (typed_text(self.program, y) or comma_for_colon(
                             self.program, stat, [v for v in self.paper[key] if v is not None])))
            if y is not None:
                c.diagnosis = "hard-coded: a typed statistic"
                typed.append(f"{LABELS[key].lower()} {STAT_NAMES[stat]} ({cell_name(*y)})")
        if typed:       # statistics typed in: the log's answers are not its own
            uncredit(self.rep, PART, "the Field Log's " + ", ".join(typed) + " are "
                     "typed numbers, not computed over the launches")

    def without_flagged(self, x, key, data):
        """The data of a statistic that picks its launches by a condition (AVERAGEIF over a
        "use?" column, AVERAGE(IF(...))) less the launches Table 1 flags, where its numbers
        are the column's launches in order; else None."""
        fns = set(T.functions(self.program.tree(x))) if self.program.tree(x) is not None \
            else set()
        if not fns & {"AVERAGEIF", "AVERAGEIFS", "SUMIF", "SUMIFS", "COUNTIF", "COUNTIFS",
                      "IF", "FILTER", "_xlfn.FILTER"} or not self.flagged[key]:
            return None
        nums = [y for y in data if is_num(self.program.value(y))]
        known = [(i + 1, w) for i, w in enumerate(self.paper[key]) if w is not None]
        if len(nums) != len(known) or any(float(self.program.value(y)) != w
                                          for y, (_, w) in zip(nums, known)):
            return None
        return [y for y, (seq, _) in zip(nums, known) if seq not in self.flagged[key]]

    def kind_of(self, x, data):
        """Which statistic x computes over its data: by its value, then its function."""
        v = self.program.value(x)
        if not is_num(v):
            return None
        if x in self.scale:                # a statistic of the launches in another unit
            kind = statistic_kind(self.program, v / self.scale[x], data)
            if kind is not None and kind != "count":
                return kind
        return statistic_kind(self.program, v, data, x, self.text_as_zero, self.parses_flags)

    def data_check(self, found) -> None:
        """The launch data the required statistics read, against Table 1 as printed."""
        prog = self.program
        problems = []
        for key in ("apogee_m", "thrust_time_s"):
            hit = next((v for (k, s), v in found.items() if k == key), None)
            if hit is None:
                continue
            x, data = hit
            paper = self.paper[key]
            nums = [(y, prog.value(y)) for y in data]
            texts = [(y, v) for y, v in nums if isinstance(v, str) and leading_number(v)
                     is not None and x not in self.parses_flags]
            values = [v for v in (self.number(y, x) for y in data) if v is not None]
            known = [v for v in paper if v is not None]
            if texts and len(values) <= len(known):    # (more: a raw line and its parsed copy)
                shown = ", ".join(f"'{v}' ({cell_name(*y)})" for y, v in texts[:3])
                how = (f"and {cell_name(*x)}'s AVERAGEA/STDEVA count them as 0" if
                       x in self.text_as_zero else "so they are skipped by the statistics "
                       f"({len(values)} launches instead of {len(known)})")
                problems.append(f"the {LABELS[key].lower()} values {shown} are typed as text "
                                f"(number and flag in one cell), {how}: type the "
                                "number and keep the flag in its own cell")
                continue
            missing = Counter(known) - Counter(values)
            extra = Counter(values) - Counter(known)
            flagged = Counter(self.flagged[key].values())
            if missing and not extra and missing == flagged:
                problems.append(f"the {LABELS[key].lower()} statistics ({cell_name(*x)}) leave "
                                "out the launches Table 1 flags, "
                                f"{self.launches_text(key, sorted(self.flagged[key]))}: "
                                "flagged rows dropped, while the paper's statistics count "
                                f"them ({len(known)} launches)")
            elif missing and not extra:
                problems.append(misses_text(prog, LABELS[key].lower(), x, data, values, paper,
                                            missing, lambda n: self.launches_text(key, [n])))
            elif extra and not texts:
                order = [prog.value(y) for y in data]
                bad = next(((i, v) for i, (v, w) in enumerate(zip(order, paper))
                            if is_num(v) and w is not None and v != w), None)
                if bad is not None:
                    i, v = bad
                    problems.append(f"{parsed_from(prog, data[i])} launch {i + 1}'s "
                                    f"{LABELS[key].lower()} is {fmt(v)} ({cell_name(*data[i])})"
                                    f" where Table 1 prints {fmt(paper[i])}")
                else:
                    problems.append(f"the {LABELS[key].lower()} data differ from Table 1 "
                                    f"({', '.join(fmt(v) for v in list(extra)[:3])} are not "
                                    "in it)")
        if problems:
            msg = problems[0][0].upper() + problems[0][1:] + "."
            self.data_problem = msg
            self.add(f"{TITLE}: launch data", None, None, None, None, False, msg, diagnosis=msg)
        else:
            self.data_problem = None
            self.add(f"{TITLE}: launch data", None, None, None, None, True,
                     "the statistics read Table 1's launches")

    def line_key(self, x):
        """The Table 1 column of the data a statistic sits in line with: the run of typed
        values right above it (other statistics and up to 3 empty cells between), or, for a
        transposed log, right left of it; None when it sits apart (a summary block)."""
        sheet, r, c = x
        for step in ((-1, 0), (0, -1)):
            run, gap, rr, cc = [], 0, r + step[0], c + step[1]
            while rr >= 1 and cc >= 1 and len(run) < 60:
                y = (sheet, rr, cc)
                v = self.program.value(y)
                if self.program.is_formula(y) and not run:
                    pass
                elif v is None or v == "":
                    if run:
                        break
                    gap += 1
                    if gap > 3:
                        break
                elif self.program.is_formula(y):
                    break
                else:
                    run.append(y)
                rr, cc = rr + step[0], cc + step[1]
            if len(run) >= 10:
                key = self.column_of(run)
                if key is not None:
                    return key
        return self.heading_key(x)

    def row_label_key(self, x):
        """The Table 1 column the label left of a statistic names ("Mean thrust time (s)"),
        the first text within 3 cells; None when it names none. A statistic labelled with a
        column is meant for that column, wherever it sits (under another column's data, say):
        it is that column's when it reads it, and over the wrong column when it does not."""
        sheet, r, c = x
        for cc in range(c - 1, max(0, c - 4), -1):
            text = self.program.constant((sheet, r, cc))
            if isinstance(text, str) and text.strip():
                key = column_named(text)
                if key is not None:
                    self.headings[x] = text.strip()
                return key
        return None

    def heading_key(self, x):
        """The Table 1 column a statistic in a summary block is headed with: the text above
        its column of statistics, or left of its row of them, naming one column of the log
        ("Thrust time (s)"); None when neither names one, or they name two."""
        sheet, r, c = x
        keys = set()
        for dr, dc in ((-1, 0), (0, -1)):
            rr, cc = r + dr, c + dc
            while rr >= 1 and cc >= 1 and self.program.is_formula((sheet, rr, cc)):
                rr, cc = rr + dr, cc + dc
            text = self.program.constant((sheet, rr, cc)) if rr >= 1 and cc >= 1 else None
            key = column_named(text) if isinstance(text, str) else None
            if key is not None:
                keys.add(key)
                self.headings[x] = text.strip()
        if len(keys) != 1:
            self.headings.pop(x, None)
            return None
        return keys.pop()

    def wrong_column(self, x, key, kind, line, data) -> None:
        """A statistic in line with one column of the log that reads another."""
        label = f"{LABELS[line]} {STAT_NAMES[kind]}"
        read = ", ".join(f"{cell_ref(a, b)}:{cell_ref(e, f)}"
                         for _, a, b, e, f in self.program.areas(x)[:2])
        where = f"is headed '{self.headings[x]}'" if x in self.headings else \
            f"is in line with the {LABELS[line].lower()} data"
        msg = (f"{label} ({cell_name(*x)}) {where} but computes the {STAT_NAMES[kind]} of the "
               f"{LABELS[key]} column ({read}): the statistic is computed over the wrong "
               "column.")
        self.add(f"{TITLE}: {label}", x[0], cell_ref(x[1], x[2]),
                 getattr(self.paper_stats[line], kind, None), self.program.value(x), False,
                 msg, diagnosis=f"the {LABELS[line].lower()} {STAT_NAMES[kind]} is computed "
                 f"over the wrong column ({LABELS[key]})")

    def number(self, y, x=None):
        """The launch value of cell ``y`` as statistic ``x`` reads it: a number, or a flagged
        text's leading number where ``x`` parses the flags itself; else None."""
        v = self.program.value(y)
        if is_num(v):
            return float(v)
        return leading_number(v) if x in self.parses_flags and isinstance(v, str) else None

    def coverage(self, key, data, x=None):
        """Which of Table 1's launches a statistic reads: ("all", ()); ("dropped",
        launches) when exactly the launches Table 1 flags with a letter are left out;
        ("misses", launches) when others are; ("other", ()) when the data differ."""
        values = Counter(v for v in (self.number(y, x) for y in data) if v is not None)
        paper = self.paper[key]
        missing = Counter(v for v in paper if v is not None) - values
        if values - Counter(v for v in paper if v is not None):
            return "other", ()
        if not missing:
            return "all", ()
        flagged = self.flagged[key]
        if flagged and missing == Counter(flagged.values()):
            return "dropped", tuple(sorted(flagged))
        out = []
        for v, n in missing.items():
            seq = [i + 1 for i, w in enumerate(paper) if w == v]
            plain = [i for i in seq if i not in flagged]
            out.extend((plain or seq)[-n:])
        return "misses", tuple(sorted(out))

    def launches_text(self, key, which) -> str:
        return ", ".join(f"{i} ({fmt(self.paper[key][i - 1])}"
                         + (f" {self.flag_text[key][i]}" if self.flag_text[key][i] else "")
                         + ")" for i in which)

    def flag_notes(self) -> None:
        """Flagged launches kept or dropped, per column: a note when each column's statistics
        agree, a failed check when they do not."""
        kept, dropped, counted = [], [], []
        for key, seen in sorted(self.coverage_seen.items()):
            flagged = tuple(sorted(self.flagged[key]))
            if not flagged:
                continue
            which = self.launches_text(key, flagged)
            if "all" in seen and "dropped" in seen:
                msg = (f"The {LABELS[key].lower()} statistics treat Table 1's flagged "
                       f"launch{'es' if len(flagged) > 1 else ''} {which} two ways: "
                       f"{', '.join(seen['all'])} keep it, {', '.join(seen['dropped'])} drop "
                       "it: keep or drop the flagged rows in every statistic.")
                self.add(f"{TITLE}: {LABELS[key]} flagged launches", None, None, None, None,
                         False, msg, diagnosis="flagged rows kept in some statistics and "
                         "dropped in others")
            elif "dropped" in seen:
                (counted if key in REQUIRED_KEYS else dropped).append(
                    f"{LABELS[key]} (launch {which})")
            elif "all" in seen:
                kept.append(f"{LABELS[key]} (launch {which})")
        parts = []
        if kept:
            parts.append("kept in the statistics of " + "; ".join(kept))
        if dropped:
            parts.append("dropped from the statistics of " + "; ".join(dropped)
                         + ", which the paper does not report: accepted")
        if counted:
            parts.append("dropped from the statistics of " + "; ".join(counted)
                         + ", which the paper counts")
        if parts:
            self.rep.notes.append(f"{TITLE}: Table 1's flagged launches are "
                                  + "; ".join(parts))

    def stat_check(self, key, want, kind, x, data) -> None:
        expected = paper_stat(self.paper_stats[key], want)
        label = f"{LABELS[key]} {STAT_NAMES[want]}"
        mode, which = self.coverage(key, data, x)
        if mode in ("all", "dropped"):
            self.coverage_seen.setdefault(key, {}).setdefault(mode, []).append(
                STAT_NAMES[want])
        if mode == "dropped" and key not in REQUIRED_KEYS:
            # the paper reports no statistic of this column: leaving out the launches Table 1
            # marks with a letter is a choice, judged on the launches it keeps
            expected = paper_stat(column_stats([v for i, v in enumerate(self.paper[key])
                                                if i + 1 not in which]), want)
        f = Found(x[0], x[1], x[2], "role", label_of(self.program, x))
        unit = "" if want == "count" else UNITS[key]
        known = [v for v in self.paper[key] if v is not None]
        diag = usual_mistakes(LABELS[key].lower(), want, known, expected, len(self.flagged[key]))
        c = self.ctx.check_value(PART, TITLE, label, f, expected, unit, weight=self.W,
                                 diagnoses=diag)
        c.name = f"{TITLE}: {label}"
        if kind != "count" and frozen(self.program, x, data):     # =97.67+0*SUM(D4:D30)
            c.passed = False
            c.message = c.student_message = (
                f"{label} ({cell_name(*x)}) shows {fmt(self.program.value(x))}, a number "
                f"typed in its formula ({(self.program.formula(x) or '')[:60]}): it does not "
                "move when the launches change, so it is typed, not computed over them.")
            c.diagnosis = "hard-coded: a typed statistic"
            self.typed_stats.append(f"{label.lower()} ({cell_name(*x)})")
            return
        if not c.passed and mode == "misses" and key not in REQUIRED_KEYS:
            n = sum(1 for v in self.paper[key] if v is not None)
            why = (f"the {LABELS[key].lower()} range misses launch "
                   f"{self.launches_text(key, which)}: {n - len(which)} launches, not {n}")
            c.message += f" The {why[4:]}."
            c.diagnosis = why
        past = "" if c.passed or c.diagnosis else range_past_log(self.program, x, data)
        if past:
            c.message, c.diagnosis = f"{c.message} {past}", past
        if not c.passed and self.data_problem and kind == want:
            data = next((ch for ch in self.rep.checks if ch.name == f"{TITLE}: launch data"),
                        None)
            if data is not None and not data.passed:
                from ..context import link
                link(data, c, f"{label} ({c.sheet}!{c.cell})")


def check(ctx, base) -> None:
    FieldLog(ctx, base).run()


__all__ = ["check"]
