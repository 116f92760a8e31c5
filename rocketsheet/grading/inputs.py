"""A numerical sheet's inputs, identified by their role in the table's formulas.

The step Δt is what speed and height multiply by; the burn time is what the thrust column
compares the time with; the thrust is the value it takes while the engine burns; the launch and
burnout masses are the two values of the mass; g is the constant the weight multiplies the mass
by; the area, Cd and ρ are the constants beside V² in the drag. Labels ("Coefficient of drag",
"ρ", "Time step") and values only break ties, and find what no formula names.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

from . import formula
from .locate import Found
from .report import is_num

# Label patterns (normalised words) of each input, best first.
CONCEPTS = {
    "dt": [r"delta ?t|dt|time step|time increment|timestep|step size|increment|paso de tiempo"
           r"|paso|incremento de tiempo|delta t s|intervalo"],
    "burn_time": [r"(engine |motor )?(burn|burning|thrust|combustion|burnout)( time| duration)"
                  r"( bt| tb)?|bt|tb|t b|t burn|tiempo de (combustion|quemado)|duracion"
                  r"( del empuje)?"],
    "impulse": [r"(total |engine |motor )?impulse( i| it| total)?( i)?|i|it|impulso( total)?"],
    "thrust": [r"(average |avg |mean )?(engine )?thrust( force)?( t| f| ft)?"
               r"( impulse burn time)?|empuje( promedio)?|f|t"],
    "m0": [r"(launch|lift ?off|liftoff|initial|starting|start|total|gross|takeoff)( rocket)?"
           r" mass( of model)?( m0| mo| m| mi)?|m0|mo|mi|masa inicial|masa total|rocket mass m"
           r"|rocket mass"],
    "rest": [r"mass at rest( m)?|rest mass|model( mass)?|model \+ engine.*|rocket mass incl.*"
             r"|rocket incl.*|dry mass incl.*"],
    "payload": [r"payload( mass)?|altimeter( \+ wires)?|wires \+ payload|carga( util)?"],
    "mp": [r"propellant( mass)?( mp)?|mp|fuel( mass)?|masa (del )?propelente|propelente"],
    "mb": [r"(burn ?out|final|empty|after burnout|post burn)( rocket)? mass( mb)?|mass after"
           r" burn ?out|mb|masa final"],
    "diameter": [r"(body |rocket |tube |body tube )?diameter( d)?|d|dia|diametro"],
    "area": [r"(frontal |cross section(al)? |reference )?area( a)?( of rocket)?|a|area"],
    "rho": [r"(air )?density( rho)?( of air)?|rho|air density rho|densidad( del aire)?"],
    "cd": [r"(drag )?coefficient( of drag)?( cd| c)?|cd|c|c d|coeficiente de arrastre"
           r"|drag coeff.*"],
    "g": [r"g|gravity( acceleration)?|gravitational (acceleration|constant)|acceleration"
          r" (of|due to) gravity|gravedad|g value.*"],
}
#: the assignment's unit of each input, and the factors of a value typed in another unit
UNIT_MISTAKES = {
    "diameter": (("cm", 100.0), ("mm", 1000.0), ("in", 39.3701)),
    "m0": (("g", 1000.0),), "mb": (("g", 1000.0),), "mp": (("g", 1000.0),),
    "rest": (("g", 1000.0),), "payload": (("g", 1000.0),),
    "dt": (("ms", 1000.0),), "burn_time": (("ms", 1000.0),),
}


@dataclass
class Role:
    key: str
    found: Found | None = None
    value: float | None = None
    how: str = ""              #: "role", "label", "literal", "derived"
    unit: str = ""


@dataclass
class SheetInputs:
    roles: dict = field(default_factory=dict)   #: key -> Role
    cutoff: str = "through"
    time_literal: float | None = None           #: the time column steps by a typed number
    notes: list = field(default_factory=list)
    curve: "Curve | None" = None                #: the thrust curve the thrust column reads

    def v(self, key):
        r = self.roles.get(key)
        return r.value if r and is_num(r.value) else None


def split_if(text: str) -> tuple[str, str, str] | None:
    """The condition, then and else parts of the first IF( in ``text``."""
    m = re.search(r"IF\s*\(", text, re.I)
    if not m:
        return None
    depth, parts, cur = 0, [], ""
    for ch in text[m.end():]:
        if ch == "(":
            depth += 1
        elif ch == ")":
            if depth == 0:
                break
            depth -= 1
        elif ch == "," and depth == 0:
            parts.append(cur)
            cur = ""
            continue
        cur += ch
    parts.append(cur)
    while len(parts) < 3:
        parts.append("")
    return parts[0], parts[1], parts[2]


class RoleFinder:
    """The inputs of one numerical table, by role, then label."""

    def __init__(self, ctx, sheet: str, table):
        self.ctx, self.sheet, self.t = ctx, sheet, table
        self.wb = ctx.wb

    def _outside(self, text: str, row: int, col: int) -> list[tuple[str, int, int]]:
        cols = set(self.t.columns.values())
        out = []
        for ref in formula.refs(self.wb, self.sheet, text):
            if not ref.is_cell:
                continue
            if ref.sheet == self.sheet and ref.c1 in cols and not ref.row_abs and \
                    abs(ref.r1 - row) <= 2:
                continue
            if (ref.sheet, ref.r1, ref.c1) not in out:
                out.append((ref.sheet, ref.r1, ref.c1))
        return out

    def _found(self, cell, how="role") -> Found:
        s, r, c = cell
        label, unit = self.ctx.labels.label_for(s, r, c)
        return Found(s, r, c, how, label, unit)

    def _val(self, cell):
        v = self.ctx.ev.get(*cell)
        return float(v) if is_num(v) else None

    def find(self) -> SheetInputs:
        out = SheetInputs()
        roles = out.roles
        t = self.t
        rep = t.rep

        def set_role(key, cell, how="role"):
            if key in roles or cell is None:
                return
            f = self._found(cell, how)
            roles[key] = Role(key, f, self._val(cell), how, f.unit)

        # dt: what speed and height both multiply by
        sp = rep.get("speed")
        ht = rep.get("height") or rep.get("alt")
        if sp and ht:
            a = self._outside(sp[1], sp[0], t.columns["speed"])
            b = self._outside(ht[1], ht[0], t.columns.get("height", t.columns.get("alt")))
            common = [x for x in a if x in b]
            cand = common or (a if len(a) == 1 else [])
            if cand:
                set_role("dt", cand[0])
            else:
                nums = [x for x in formula.numbers(sp[1]) if 0 < x < 1]
                if nums:
                    roles["dt"] = Role("dt", None, nums[0], "literal")
        tm = rep.get("time")
        if tm:
            refs = self._outside(tm[1], tm[0], t.columns["time"])
            if "dt" not in roles and len(refs) == 1:
                set_role("dt", refs[0])
            dt_cell = roles.get("dt").found if roles.get("dt") else None
            dt_key = (dt_cell.sheet, dt_cell.row, dt_cell.col) if dt_cell else None
            if dt_key is not None and dt_key not in refs:
                nums = [x for x in formula.numbers(tm[1]) if x not in (0.0, 1.0)]
                if nums and not refs:
                    out.time_literal = nums[0]
        # burn time and thrust: the thrust column's IF(time <= Bt, T, 0); or a thrust curve
        th = rep.get("thrust")
        out.curve = find_curve(self.ctx, self.sheet, t)
        if out.curve is not None:
            th = self._curve_thrust_column() or th
            self._curve_roles(out.curve, th, set_role, roles)
        elif th:
            parts = split_if(th[1])
            if parts:
                cond, then, other = parts
                off_first = then.strip() in ("0", "0.0")   # IF(t > Bt, 0, T)
                if off_first:
                    then = other
                if "<=" in cond or ">=" in cond:
                    out.cutoff = "before" if off_first else "through"
                elif "<" in cond or ">" in cond:
                    out.cutoff = "through" if off_first else "before"
                dt_f = roles["dt"].found if "dt" in roles and roles["dt"].found else None
                dtk = (dt_f.sheet, dt_f.row, dt_f.col) if dt_f else None
                bt = [x for x in self._outside(cond, th[0], t.columns["thrust"]) if x != dtk]
                if bt:
                    set_role("burn_time", bt[0])
                else:
                    nums = [x for x in formula.numbers(cond) if x > 0.05]
                    if nums:
                        roles["burn_time"] = Role("burn_time", None, nums[0], "literal")
                tv = self._outside(then, th[0], t.columns["thrust"])
                btk = roles["burn_time"].found if "burn_time" in roles and \
                    roles["burn_time"].found else None
                btk = (btk.sheet, btk.row, btk.col) if btk else None
                tv = [x for x in tv if x != btk]
                if len(tv) == 1:
                    set_role("thrust", tv[0])
                    src = self.wb.sheets[tv[0][0]].formulas.get((tv[0][1], tv[0][2]))
                    if src:
                        ins = [x for x in formula.cell_refs(self.wb, tv[0][0], src) if x != btk]
                        if len(ins) == 1:
                            set_role("impulse", ins[0])
                elif len(tv) >= 1 and btk:
                    set_role("impulse", tv[0])
        # masses: the two values of the mass column (or of the IF inside net or acc)
        for key in ("mass", "acc", "net"):
            rr = rep.get(key)
            if not rr:
                continue
            parts = split_if(rr[1])
            if not parts:
                continue
            _, then, other = parts
            col = t.columns[key]
            a = self._outside(then, rr[0], col)
            b = self._outside(other, rr[0], col)
            if len(a) == 1 and len(b) == 1 and a[0] == b[0]:
                va = self._val(a[0])             # the same mass (or weight) on both branches
                if va is not None and 0 < va < 50:
                    set_role("m0", a[0])
                    break
                if va is not None and va < 0:
                    roles["_weights"] = Role("_weights", None, None, "role")
                    self._weights(a[0], a[0], set_role)
                    break
            if len(a) == 1 and len(b) == 1:
                va, vb = self._val(a[0]), self._val(b[0])
                if va is not None and vb is not None and 0 < va < vb < 50:
                    a, b, va, vb = b, a, vb, va        # IF(t > Bt, mb, mo)
                if va is not None and vb is not None and 0 < vb <= va < 50:
                    set_role("m0", a[0])
                    set_role("mb", b[0])
                    break
                if va is not None and vb is not None and va < 0 and vb < 0:
                    roles["_weights"] = Role("_weights", None, None, "role")
                    self._weights(a[0], b[0], set_role)
                    break
        if out.curve is not None:
            self._curve_masses(out.curve, set_role, roles)
        if "mb" in roles and roles["mb"].found:
            f = roles["mb"].found
            src = self.ctx.formula_text(f)
            if src:
                refs = formula.cell_refs(self.wb, f.sheet, src)
                m0f = roles.get("m0").found if roles.get("m0") else None
                m0k = (m0f.sheet, m0f.row, m0f.col) if m0f else None
                rest = [x for x in refs if x != m0k]
                if m0k in refs and len(rest) == 1:
                    set_role("mp", rest[0])
        if "m0" in roles and roles["m0"].found:
            f = roles["m0"].found
            src = self.ctx.formula_text(f)
            if src and re.fullmatch(r"=\s*[^*/^()]+", src) and "-" not in src:
                refs = formula.cell_refs(self.wb, f.sheet, src)
                if len(refs) == 2:
                    set_role("rest", refs[0])
                    set_role("payload", refs[1])
        # g: the constant the weight multiplies the mass by
        for key in ("net", "acc"):
            rr = rep.get(key)
            if rr and "g" not in roles:
                for cell in self._outside(rr[1], rr[0], t.columns[key]):
                    v = self._val(cell)
                    if v is not None and 9.0 < abs(v) < 10.5:
                        set_role("g", cell)
                        break
                else:
                    nums = [x for x in formula.numbers(rr[1]) if 9.0 < x < 10.5]
                    if nums and "g" not in roles:
                        roles["g"] = Role("g", None, nums[0], "literal")
        # drag: the constants beside V^2
        dr = rep.get("drag")
        if dr:
            self._drag(dr, t.columns["drag"], set_role, roles)
        self._labels(roles, skip=("thrust", "impulse", "burn_time") if out.curve else ())
        return out

    def _curve_thrust_column(self):
        """On a curve sheet, the thrust is what the net force adds in its row: when the column
        taken for the thrust (a column comparing the time in an IF, such as the impulse
        delivered, when the thrust itself has no IF) is not read by the net force and one
        other column is, that column is the thrust. Returns its (row, formula) if it moved."""
        t = self.t
        net = t.rep.get("net")
        if not net:
            return None
        sd = self.wb.sheets[self.sheet]
        others = {c for k, c in t.columns.items() if k != "thrust"}
        reads = []
        for ref in formula.refs(self.wb, self.sheet, net[1]):
            if ref.sheet == self.sheet and ref.is_cell and not ref.row_abs and \
                    ref.r1 == net[0] and ref.c1 not in others and ref.c1 not in reads:
                reads.append(ref.c1)
        if t.columns.get("thrust") in reads or len(reads) != 1:
            return None
        c = reads[0]
        text = sd.formulas.get((net[0], c))
        if not text:
            return None
        t.columns["thrust"] = c
        t.rep["thrust"] = (net[0], text)
        t.shapes["thrust"] = formula.shape(text, net[0], c)
        head = sd.constants.get((t.header_row, c)) if t.header_row else None
        if isinstance(head, str):
            from .locate import normalise
            t.headers["thrust"], t.units["thrust"] = head.strip(), normalise(head)[1]
        else:
            t.headers.pop("thrust", None)
            t.units.pop("thrust", None)
        return t.rep["thrust"]

    def _inputs_of(self, text: str, row: int) -> list[tuple[str, int, int]]:
        """The single cells a table formula reads that are not cells of its own rows (an
        absolute reference, or one outside the table's rows or sheet)."""
        lo, hi = self.t.rows[0] - 1, self.t.rows[-1]
        out = []
        for ref in formula.refs(self.wb, self.sheet, text):
            if not ref.is_cell or (ref.sheet == self.sheet and not ref.row_abs and
                                   lo <= ref.r1 <= hi):
                continue
            if (ref.sheet, ref.r1, ref.c1) not in out:
                out.append((ref.sheet, ref.r1, ref.c1))
        return out

    def _curve_roles(self, curve: "Curve", th, set_role, roles) -> None:
        """A curve sheet's burn time: the cell the thrust formula's IF compares the time
        with (the impulse and burn time are the curve's; there is no thrust input)."""
        parts = split_if(th[1]) if th else None
        if not parts:
            return
        dt = roles["dt"].found if "dt" in roles and roles["dt"].found else None
        skip = curve.cells() | ({(dt.sheet, dt.row, dt.col)} if dt else set())
        for cell in self._inputs_of(parts[0], th[0]):
            v = self._val(cell)
            if cell not in skip and v is not None and 0 < v <= 1000:
                set_role("burn_time", cell)
                return

    def _curve_masses(self, curve: "Curve", set_role, roles) -> None:
        """The cells the mass column reads: the impulse it divides the delivered impulse by
        (the value near the curve's), the launch (or burnout) mass and the propellant mass."""
        rr = self.t.rep.get("mass")
        if not rr:
            return
        total = curve.motor.total_impulse_ns
        masses = []
        taken = {(r.found.sheet, r.found.row, r.found.col) for r in roles.values() if r.found}
        for cell in self._inputs_of(rr[1], rr[0]):
            v = self._val(cell)
            if v is None or cell in curve.cells() or cell in taken:
                continue
            if v > 1 and abs(v / total - 1) < 0.5:
                set_role("impulse", cell)
            elif 0 < v < 50:
                masses.append((v, cell))
        rest = []
        for v, cell in masses:
            role = self._labelled_as(cell, ("mb", "mp"))
            if role:
                set_role(role, cell)
            else:
                rest.append((v, cell))
        rest.sort()
        if len(rest) >= 2:
            set_role("mp", rest[0][1])
            set_role("mb" if "m0" in roles else "m0", rest[-1][1])
        elif len(rest) == 1 and ("mp" in roles) != ("m0" in roles or "mb" in roles):
            set_role("m0" if "mp" in roles else "mp", rest[0][1])

    def _labelled_as(self, cell, roles) -> str | None:
        """The first of ``roles`` whose concept the whole label of ``cell`` names, or None."""
        from .locate import words
        label, _ = self.ctx.labels.label_for(*cell)
        w = words(label) if label else ""
        if w:
            for role in roles:
                if re.fullmatch(CONCEPTS[role][0], w):
                    return role
        return None

    def _weights(self, w0, wb_, set_role):
        for cell, key in ((w0, "m0"), (wb_, "mb")):
            src = self.wb.sheets[cell[0]].formulas.get((cell[1], cell[2]))
            if not src:
                continue
            for x in formula.cell_refs(self.wb, cell[0], src):
                v = self._val(x)
                if v is None:
                    continue
                if 9.0 < abs(v) < 10.5:
                    set_role("g", x)
                elif 0 < v < 50:
                    set_role(key, x)

    def _drag(self, dr, col, set_role, roles):
        cells = list(self._outside(dr[1], dr[0], col))
        seen = set()
        consts = []
        while cells:
            cell = cells.pop(0)
            if cell in seen:
                continue
            seen.add(cell)
            src = self.wb.sheets[cell[0]].formulas.get((cell[1], cell[2]))
            if src and "PI" in src.upper():
                set_role("area", cell)
                refs = formula.cell_refs(self.wb, cell[0], src)
                if len(refs) == 1:
                    label, _ = self.ctx.labels.label_for(*refs[0])
                    from .locate import words
                    if re.search(r"\b(radius|radio|r)\b", words(label) if label else ""):
                        set_role("radius", refs[0])
                    else:
                        set_role("diameter", refs[0])
                continue
            if src:
                cells.extend(formula.cell_refs(self.wb, cell[0], src))
                continue
            consts.append(cell)
        # Cd and rho: by label, else by value
        rest = []
        for cell in consts:
            role = self._labelled_as(cell, ("rho", "cd", "area", "diameter"))
            if role:
                set_role(role, cell)
            else:
                rest.append(cell)
        for cell in rest:
            v = self._val(cell)
            if v is None:
                continue
            if "rho" not in roles and 1.0 <= v <= 1.4:
                set_role("rho", cell)
            elif "cd" not in roles and 0.2 <= v <= 2.0:
                set_role("cd", cell)
            elif "area" not in roles and 0 < v < 0.1:
                set_role("area", cell)

    def _labels(self, roles, skip=()):
        """Inputs no formula role named: by label on this sheet (and the sheets the table's
        formulas read)."""
        sheets = [self.sheet] + sorted({r.found.sheet for r in roles.values()
                                        if r.found and r.found.sheet != self.sheet})
        heads = self.t.header_cells()
        self.ctx.labels.headers.setdefault(self.sheet, set()).update(heads)
        for key, pats in CONCEPTS.items():
            if key in roles or key in skip:
                continue
            if key in ("thrust", "m0", "mb") and "_weights" in roles:
                pass
            for s in sheets:
                hits = self.ctx.labels.find(s, pats, exclude=("apogee.*",))
                hits = [h for h in hits if (h.row, h.col) not in
                        {(r, c) for r in self.t.rows for c in self.t.columns.values()}
                        or h.sheet != self.sheet]
                if hits:
                    h = hits[0]
                    v = self.ctx.ev.get(h.sheet, h.row, h.col)
                    roles[key] = Role(key, h, float(v) if is_num(v) else None, "label", h.unit)
                    break


# ----------------------------------------------------------------------------------------
# A thrust curve the thrust column reads

#: functions that look a value up in a table: a thrust formula using one reads a curve
_LOOKUP = re.compile(r"\b(INDEX|MATCH|FORECAST(?:\.LINEAR)?|TREND|LOOKUP|VLOOKUP|HLOOKUP|"
                     r"XLOOKUP|OFFSET|SLOPE|INTERCEPT|SUMPRODUCT)\s*\(", re.I)
#: most points a curve table may hold, and the formulas followed from the thrust column
CURVE_MAX_POINTS = 10_000
_MAX_HELPERS = 12
#: candidate columns (and cells to extend into columns) looked at: a hostile formula naming
#: hundreds of ranges costs no more than this
_MAX_VECTORS = 16


@dataclass
class Curve:
    """The thrust curve of a sheet: its (time, thrust) points and the cells holding them."""

    time_cells: list            #: (sheet, row, col) of each point's time
    thrust_cells: list          #: (sheet, row, col) of each point's thrust
    time_s: tuple
    thrust_n: tuple
    how: str = "ranges"         #: "ranges" (a range the formulas name) or "cells"
    problem: str = ""           #: what is wrong with the table itself (times out of order)
    problem_cell: tuple | None = None

    @property
    def motor(self):
        """The curve as a :class:`~rocketsheet.model.motors.Motor` (from (0, 0): a table
        that leaves the origin out is read as the .eng files are)."""
        from ..model.motors import Motor
        t, f = list(self.time_s), list(self.thrust_n)
        if t[0] > 0:
            t.insert(0, 0.0)
            f.insert(0, 0.0)
        return Motor("curve", 0.0, 0.0, "", 0.0, 0.0, "workbook", tuple(t), tuple(f), (),
                     "workbook")

    @property
    def where(self) -> str:
        from ..engine.address import cell_ref
        (s, r1, c1), (_, r2, c2) = self.time_cells[0], self.time_cells[-1]
        (_, r3, c3), (_, r4, c4) = self.thrust_cells[0], self.thrust_cells[-1]
        return (f"{s}!{cell_ref(r1, c1)}:{cell_ref(r2, c2)} (time) and "
                f"{cell_ref(r3, c3)}:{cell_ref(r4, c4)} (thrust)")

    def cells(self) -> set:
        return set(self.time_cells) | set(self.thrust_cells)


def _num(v) -> float | None:
    return float(v) if is_num(v) else None


def find_curve(ctx, sheet: str, table) -> Curve | None:
    """The (time, thrust) table the thrust column interpolates, or None for a sheet on constant
    thrust.

    The ranges the thrust formula reads (through defined names too), and those of the helper
    cells in its own row that it reads (a MATCH column, the two bracketing points), are the
    candidate columns; so are the absolute cells it reads, each extended along its column (or
    row) as far as it holds numbers, for a formula of the team's own over single cells. The time
    column is a strictly increasing one from >= 0; the thrust column the one beside it (same
    rows or columns) with thrusts >= 0, not all 0. A sheet whose thrust formula uses no range and
    no lookup function is a curve sheet only if it reads two or more points of each.

    A thrust column that reads no curve (typed, or a constant thrust where the curve belongs)
    does not hide the curve the rest of the table reads: the formulas of the table's row that
    look something up by the row's time (the impulse delivered, a helper column), then the
    defined names ``CurveTime`` and ``CurveThrust`` of a built sheet, are looked at next.
    A curve's first time is at most 0.5 s."""
    if not table.rows:
        return None
    rep = table.rep.get("thrust") or table.rep.get("speed")
    row = rep[0] if rep else table.rows[len(table.rows) // 2]
    sd = ctx.wb.sheets[sheet]
    in_table = {c for (r, c) in sd.formulas if r == row} | set(table.columns.values())
    th = table.rep.get("thrust")
    if th:
        found = _curve_from(ctx, sheet, table, [(th[1], th[0])], in_table)
        if found is not None:
            return found
    time_col = table.columns.get("time")

    def looks_up_time(text):        # a lookup by this row's time: the curve's own signature
        return bool(_LOOKUP.search(text)) and time_col is not None and any(
            x.sheet == sheet and x.is_cell and not x.row_abs and x.r1 == row and
            x.c1 == time_col for x in formula.refs(ctx.wb, sheet, text))
    others = [(text, row) for (r, c), text in sorted(sd.formulas.items())
              if r == row and (not th or c != table.columns.get("thrust"))
              and looks_up_time(text)]
    found = _curve_from(ctx, sheet, table, others, in_table)
    if found is not None:
        return found
    names = [n for n in ("CURVETIME", "CURVETHRUST") if n in ctx.wb.names]
    if len(names) == 2:
        return _curve_from(ctx, sheet, table, [("=" + ",".join(names), row)], in_table)
    return None


def _curve_from(ctx, sheet: str, table, todo: list, in_table: set) -> Curve | None:
    """The curve the formulas ``todo`` ((text, row) of the table) read, with the helper cells
    of their row; ``in_table``: the time-step table's own columns (never a curve)."""
    wb, ev = ctx.wb, ctx.ev
    lo, hi = table.rows[0] - 1, table.rows[-1]
    time_col = table.columns.get("time")
    todo = list(todo)
    seen: set = set()
    ranges: list = []
    anchors: list = []
    lookup = False
    while todo and len(seen) <= _MAX_HELPERS + len(todo):
        text, row = todo.pop()
        if _LOOKUP.search(text):
            lookup = True
        for ref in formula.refs(wb, sheet, text):
            if ref.sheet == sheet and ref.c1 == ref.c2 and ref.c1 in in_table and \
                    ref.r1 <= hi and ref.r2 >= lo and ref.r2 > ref.r1:
                continue             # a range of the time-step table itself
            if not ref.is_cell:
                ranges.append(ref)
                continue
            local = ref.sheet == sheet and not ref.row_abs and lo <= ref.r1 <= hi
            if local and ref.r1 == row and ref.c1 != time_col and \
                    (ref.r1, ref.c1) not in seen:           # a helper cell of this row
                seen.add((ref.r1, ref.c1))
                src = wb.sheets[sheet].formulas.get((ref.r1, ref.c1))
                if src:
                    todo.append((src, row))
            elif not local:
                anchors.append(ref)
    if not ranges and not anchors:
        return None
    vectors = []       # (sheet, axis, fixed, [(position, value, typed)])

    def vector(s, axis, fixed, a, b):
        sd = wb.sheets.get(s)
        if sd is None or b - a + 1 > CURVE_MAX_POINTS:
            return None
        pts = []
        for pos in range(a, b + 1):
            r, c = (pos, fixed) if axis == "col" else (fixed, pos)
            pts.append((pos, _num(ev.get(s, r, c)), (r, c) not in sd.formulas))
        return (s, axis, fixed, pts)

    def run_of(s, axis, fixed, pos):
        """The run of numbers along ``axis`` through ``pos``."""
        def number(q):
            r, c = (q, fixed) if axis == "col" else (fixed, q)
            return q >= 1 and _num(ev.get(s, r, c)) is not None
        if not number(pos):
            return None
        a = b = pos
        while number(a - 1) and pos - a < CURVE_MAX_POINTS:
            a -= 1
        while number(b + 1) and b - pos < CURVE_MAX_POINTS:
            b += 1
        return a, b

    for ref in ranges[:_MAX_VECTORS]:
        if ref.r2 > ref.r1:
            for c in range(ref.c1, min(ref.c2, ref.c1 + 8) + 1):
                vectors.append(vector(ref.sheet, "col", c, ref.r1, ref.r2))
        else:
            vectors.append(vector(ref.sheet, "row", ref.r1, ref.c1, ref.c2))
    from_cells = not vectors
    if from_cells:
        for ref in list(dict.fromkeys(anchors))[:2 * _MAX_VECTORS]:
            if ref.sheet == sheet and ref.c1 in in_table and lo <= ref.r1 <= hi:
                continue
            for axis, fixed, pos in (("col", ref.c1, ref.r1), ("row", ref.r1, ref.c1)):
                span = run_of(ref.sheet, axis, fixed, pos)
                if span and span[1] - span[0] >= 2:
                    vectors.append(vector(ref.sheet, axis, fixed, *span))
    vectors = [v for v in dict.fromkeys(tuple((v[0], v[1], v[2], tuple(v[3])))
                                        for v in vectors if v)][:_MAX_VECTORS]
    best = None
    for tv in vectors:
        for fv in vectors:
            if fv is tv or fv[:2] != tv[:2] or fv[2] == tv[2]:
                continue
            fmap = {pos: (val, typed) for pos, val, typed in fv[3]}
            pts = [(pos, t, f, typed and fmap[pos][1]) for pos, t, typed in tv[3]
                   if t is not None and pos in fmap and (f := fmap[pos][0]) is not None]
            if len(pts) < 3:
                continue
            times = [p[1] for p in pts]
            thrusts = [p[2] for p in pts]
            # a curve starts at (or near) ignition, its times increasing; a point or two out
            # of order (a typo) is reported, and left out
            drops = [i for i in range(1, len(times)) if times[i] <= max(times[:i])]
            if not 0 <= times[0] <= 0.5 or max(times) > 1000 or len(drops) > 2 or \
                    len(times) - len(drops) < 3:
                continue
            if min(thrusts) < 0 or max(thrusts) <= 0:
                continue
            if from_cells:
                used = {(a.sheet, a.r1, a.c1) for a in anchors}
                rc = (lambda q, ax=tv[1], x=tv[2]: (q, x) if ax == "col" else (x, q))
                n_t = sum((tv[0], *rc(p[0])) in used for p in pts)
                rf = (lambda q, ax=fv[1], x=fv[2]: (q, x) if ax == "col" else (x, q))
                n_f = sum((fv[0], *rf(p[0])) in used for p in pts)
                if not lookup and (n_t < 2 or n_f < 2):
                    continue
            rising = all(b > a for a, b in zip(thrusts, thrusts[1:]))
            typed = sum(p[3] for p in pts)
            score = (not rising, typed, not drops, len(pts), -abs(tv[2] - fv[2]))
            if best is None or score > best[0]:
                best = (score, tv, fv, pts, drops)
    if best is None:
        return None
    _, tv, fv, pts, drops = best

    def cell(v, pos):
        return (v[0], pos, v[2]) if v[1] == "col" else (v[0], v[2], pos)
    problem, at = "", None
    if drops:
        from ..engine.address import cell_ref
        i = drops[0]
        at = cell(tv, pts[i][0])
        problem = (f"the thrust curve's times do not increase: {at[0]}!{cell_ref(at[1], at[2])} "
                   f"is {pts[i][1]:g} s, after {max(p[1] for p in pts[:i]):g} s (MATCH needs "
                   "them in increasing order); the point is left out of the reference")
        pts = [p for k, p in enumerate(pts) if k not in drops]
    return Curve([cell(tv, p[0]) for p in pts], [cell(fv, p[0]) for p in pts],
                 tuple(p[1] for p in pts), tuple(p[2] for p in pts),
                 "cells" if from_cells else "ranges", problem, at)


def to_inputs(si: SheetInputs, base, p_kind: str = "numerical"):
    """(Inputs or None, what is missing) from the roles: the workbook's own values, SI as its
    formulas use them, g as a magnitude."""
    v = si.v
    ch = {}
    m0 = v("m0")
    if v("rest") is not None and v("payload") is not None:
        ch["rest_mass_kg"], ch["payload_mass_kg"] = v("rest"), v("payload")
    elif m0 is not None:
        ch["rest_mass_kg"], ch["payload_mass_kg"] = m0, 0.0
    elif v("rest") is not None:
        ch["rest_mass_kg"], ch["payload_mass_kg"] = v("rest"), v("payload") or 0.0
    launch = ch.get("rest_mass_kg", 0) + ch.get("payload_mass_kg", 0) if ch else None
    if v("mp") is not None:
        ch["propellant_mass_kg"] = v("mp")
    elif v("mb") is not None and launch:
        ch["propellant_mass_kg"] = launch - v("mb")
    if v("diameter") is not None:
        ch["diameter_m"] = v("diameter")
    elif v("radius") is not None:
        ch["diameter_m"] = 2 * v("radius")
    elif v("area") is not None and v("area") > 0:
        ch["diameter_m"] = 2 * math.sqrt(v("area") / math.pi)
    for key, param in (("rho", "air_density_kgm3"), ("cd", "drag_coefficient"),
                       ("dt", "dt_s"), ("burn_time", "burn_time_s"),
                       ("impulse", "total_impulse_ns")):
        if v(key) is not None:
            ch[param] = v(key)
    if v("g") is not None:
        ch["g_mps2"] = abs(v("g"))
    if si.curve is not None:     # the motor is the curve: its impulse and burn time
        motor = si.curve.motor
        ch["total_impulse_ns"] = motor.total_impulse_ns
        ch["burn_time_s"] = motor.burn_time_s
    if "total_impulse_ns" not in ch and v("thrust") and "burn_time_s" in ch:
        ch["total_impulse_ns"] = v("thrust") * ch["burn_time_s"]
    if "burn_time_s" not in ch and v("thrust") and "total_impulse_ns" in ch:
        ch["burn_time_s"] = ch["total_impulse_ns"] / v("thrust")
    needed = {"total_impulse_ns": "the impulse (or the thrust)", "burn_time_s": "the burn time",
              "rest_mass_kg": "the launch mass", "propellant_mass_kg":
              "the propellant or burnout mass", "dt_s": "the time step Δt",
              "g_mps2": "g", "diameter_m": "the diameter (or the area)",
              "drag_coefficient": "Cd", "air_density_kgm3": "the air density ρ"}
    missing = [text for k, text in needed.items() if k not in ch]
    if missing:
        return None, missing, ch
    return base.replace(**ch), [], ch
