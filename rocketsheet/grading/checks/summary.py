"""The summary cells of a time-step table (apogee, its time, max speed, max acceleration):
found by our defined names, by being a formula over the table (MAX of the height column is the
apogee, whatever its label), then by label; checked against the reference flight, not the one
cut to the table; a wrong one that only mirrors a wrong column is summarised under it."""

from __future__ import annotations

import re

from ...engine.values import XlErr
from .. import formula
from ..context import link
from ..locate import Found
from ..report import fmt, is_num


_MAX_OF = re.compile(r"=\s*MAX\s*\((.*)\)\s*", re.I)
_LOOKUP_CALL = re.compile(r"(INDEX|LOOKUP|VLOOKUP|XLOOKUP|HLOOKUP)\s*\(", re.I)


_WORD = re.compile(r"[A-Za-z_\\][A-Za-z0-9_.]*")


def _summary_formulas(ctx) -> list:
    """(sheet, row, col, text, MAX match or None) of the formula cells that are a MAX or
    may call a lookup function (INDEX or ...LOOKUP: an X or a K), in sheet and cell order:
    the only ones summary_cells can take. Found once per workbook (the numerical and web
    parts both ask)."""
    found = ctx.memo.get("summary formulas")
    if found is None:
        found = ctx.memo["summary formulas"] = []
        max_of = _MAX_OF.fullmatch
        for s, sd in ctx.wb.sheets.items():
            for (r, c), text in sd.formulas.items():
                if "X" in text or "x" in text:
                    found.append((s, r, c, text, max_of(text)))
                elif "K" in text or "k" in text:
                    found.append((s, r, c, text, None))
    return found


def _may_hold_range(text: str, names: set) -> bool:
    """Whether formula.refs(text) can hold a range: one written with ":", or a defined name
    (each name formula.refs resolves is a whole word of the text, in ``names`` upper case)."""
    if ":" in text:
        return True
    return bool(names) and any(w.upper() in names for w in _WORD.findall(text))


class SummaryChecks:
    """Mixed into the table parts (Numerical, Web Numerical)."""

    # -- summary -------------------------------------------------------------------------

    SUMMARY = (("apogee", "apogee_m", "m", "Apogee", "height"),
               ("apogee_time", "apogee_time_s", "s", "Time of apogee", "time"),
               ("max_speed", "max_speed_mps", "m/s", "Max speed", "speed"),
               ("max_acc", "max_acceleration_mps2", "m/s^2", "Max acceleration", "acc"))
    NAMES = {"apogee": "Apogee_Numerical", "apogee_time": "ApogeeTime_Numerical",
             "max_speed": "MaxSpeed_Numerical", "max_acc": "MaxAcceleration_Numerical"}
    LABELS = {
        "apogee": [r"apogee( height| altitude)?|max(imum)? (height|altitude)|peak (height|"
                   r"altitude)|highest point|apogeo|altura maxima|apogee h max|h max|"
                   r"predicted apogee|apogee numerical|numerical apogee"],
        "apogee_time": [r"time (of|at|to) apogee|apogee time|t apogee|time to peak|"
                        r"tiempo (de|al) apogeo"],
        "max_speed": [r"max(imum)?\.? (speed|velocity)|peak (speed|velocity)|v ?max|"
                      r"velocidad maxima"],
        "max_acc": [r"max(imum)?\.? acceleration|peak acceleration|a ?max|"
                    r"aceleracion maxima"],
    }

    def summary(self, full, ref, scheme, results, first_root, roots):
        t, ctx = self.t, self.ctx
        cells = self.summary_cells()
        rep = self.rep
        for key, attr, unit, label, col in self.SUMMARY:
            if key not in self.weights:
                continue
            f = cells.get(key)
            expected = getattr(full, attr) if not scheme else getattr(
                getattr(self, "scheme_full", full), attr)
            if key == "apogee" and f is not None:
                ctx.apogees[self.part] = f
            if key == "apogee" and self.kind == "numerical":
                rep.apogee_expected_m = full.apogee_m
                shown = self.shown_apogee(f)
                rep.apogee_shown = shown
                rep.apogee_found_m = float(shown) if is_num(shown) else None
            if f is None:
                if key == "apogee":
                    hs = self.values(col) if col in t.columns else []
                    top = max([h for h in hs if is_num(h)], default=None)
                    self.add(key, f"{self.title}: {label}", t.sheet, None, expected, None,
                             False, f"no apogee cell found: looked for a formula taking the "
                             f"MAX of the height column, the defined name "
                             f"{self.NAMES.get(key)}, and a label such as 'Apogee' on sheet "
                             f"{t.sheet!r}; the table's largest height is {fmt(top, 'm')}.")
                else:
                    self.checks[key] = ctx.follow(self.part, self.title, label,
                                                  self.checks.get(col), self.weights[key],
                                                  f"{label.lower()} cell")
                continue
            if key == "apogee_time" and f.unit == "ms" and is_num(expected):
                expected, unit = expected * 1000.0, "ms"
            c = ctx.check_value(self.part, self.title, f.label or label, f, expected, unit,
                                weight=self.weights[key],
                                diagnoses=lambda a=attr: self.summary_diagnoses(a, full))
            c.name = f"{self.title}: {label}"
            self.checks[key] = c
            if scheme and key == "apogee" and is_num(ctx.value(f)):
                fv = ctx.value(f)
                within = abs(fv - full.apogee_m) <= ctx.tol.scheme_rel * abs(full.apogee_m)
                c.passed = ctx.tol.close(fv, expected) and within
                c.expected = full.apogee_m
                c.message = (f"Apogee ({f.where}) is {fmt(fv, 'm')} (scheme: {scheme}); the "
                             f"reference scheme gives {fmt(full.apogee_m, 'm')}, "
                             f"{abs(fv - full.apogee_m) / full.apogee_m:.1%} apart")
            if not c.passed:
                self.summary_root(key, c, f, col, results, first_root, roots)

    def summary_diagnoses(self, attr, full):
        out = []
        tc = self.checks.get("reaches_apogee")
        return out if tc is None else out

    def summary_root(self, key, c, f, col, results, first_root, roots):
        """A wrong summary cell that only reflects a wrong table column (or a short table)."""
        v = self.ctx.value(f)
        if isinstance(v, XlErr) and (roots or first_root):
            owner = roots[0] if roots else first_root[1]
            if owner is not c:
                link(owner, c, c.name.split(": ")[-1] + f" ({c.sheet}!{c.cell}, {v})")
            return
        if col not in self.t.columns:
            return
        vals = [x for x in self.values(col) if is_num(x)]
        shown = None
        if key in ("apogee", "max_speed", "max_acc") and vals:
            shown = max(vals)
        if key == "apogee_time" and "height" in self.t.columns:
            hs = self.values("height")
            idx = [i for i, h in enumerate(hs) if is_num(h)]
            if idx:
                top = max(idx, key=lambda i: hs[i])
                tv = self.values("time")
                shown = tv[top] if top < len(tv) else None
                if is_num(shown) and self.t.units.get("time") == "ms" and is_num(v) and \
                        abs(v - shown * 1000) < 1e-6 * max(1, abs(v)):
                    shown = v
        if not (is_num(v) and is_num(shown) and abs(v - shown) <= 1e-9 * max(1, abs(v))):
            return
        short = self.checks.get("reaches_apogee")
        owner = None
        if short is not None and not short.passed:
            owner = short
        elif col in results and results[col][0]:
            owner = self.checks.get(col)
            while owner is not None and owner.downstream:
                owner = first_root[1] if first_root else (roots[0] if roots else None)
                break
        elif roots:
            owner = roots[0]
        if owner is None or owner is c:
            return
        link(owner, c, c.name.split(": ")[-1] + f" ({c.sheet}!{c.cell})")

    def shown_apogee(self, f):
        if f is not None:
            v = self.ctx.value(f)
            return v if (is_num(v) or isinstance(v, XlErr)) else None
        col = "height" if "height" in self.t.columns else "alt"
        if col not in self.t.columns:
            return None
        hs = [h for h in self.values(col) if is_num(h)]
        return max(hs) if hs else None

    def summary_cells(self) -> dict:
        """Result cells: our defined names, formulas over the table (MAX of the height column
        is the apogee, whatever its label), then labels."""
        ctx, t = self.ctx, self.t
        out = {}
        for key, name in self.NAMES.items():
            f = ctx.labels.by_name(name)
            if f is not None:
                out[key] = f
        colmap = {"height": "apogee", "alt": "apogee", "speed": "max_speed", "acc": "max_acc"}
        table_cols = set(t.columns.values())
        names = set(ctx.wb.names)
        for s, r, c, text, m in _summary_formulas(ctx):
            if s == t.sheet and c in table_cols and t.rows[0] <= r <= t.rows[-1]:
                continue
            if m and _may_hold_range(m.group(1), names):
                for ref in formula.refs(ctx.wb, s, m.group(1)):
                    if ref.sheet == t.sheet and ref.c1 == ref.c2 and ref.r2 > ref.r1:
                        for k, cc in t.columns.items():
                            if cc == ref.c1 and k in colmap and colmap[k] not in out:
                                lab, un = ctx.labels.label_for(s, r, c)
                                out[colmap[k]] = Found(s, r, c, "role", lab, un)
            if "apogee" in out and "apogee_time" not in out and \
                    _LOOKUP_CALL.search(text) and "time" in t.columns:
                cols = {ref.c1 for ref in formula.refs(ctx.wb, s, text) if ref.sheet ==
                        t.sheet}
                if t.columns["time"] in cols:
                    lab, un = ctx.labels.label_for(s, r, c)
                    out["apogee_time"] = Found(s, r, c, "role", lab, un)
        heads = t.header_cells()
        ctx.labels.headers.setdefault(t.sheet, set()).update(heads)
        trows, tcols = set(t.rows), set(t.columns.values())     # the table's cells
        sheets = [t.sheet] + [s for s in ctx.wb.sheets if s != t.sheet]
        for key, pats in self.LABELS.items():
            if key in out:
                continue
            for s in sheets[:1]:
                hits = [h for h in ctx.labels.find(s, pats, exclude_unit="ft")
                        if not (h.row in trows and h.col in tcols) and h.unit != "ft"]
                if hits:
                    out[key] = hits[0]
                    break
        return out
