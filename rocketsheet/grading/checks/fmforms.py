"""How the Fehskens-Malewicki formulas are spelled: the functions a result's formula uses
(TANH, LN of COSH, ATAN, and their spellings with EXP, SINH over COSH, ASIN), read off its
tree, and the cells of a workbook worth looking at for them (grading/checks/fm.py finds the
part with these)."""

from __future__ import annotations

from ...engine.colruns import kept_cells
from .. import trees as T
from ..locate import normalise
from ..roles import label_of


def _is_log(n) -> bool:
    return n[0] == "fn" and n[1] in ("LN", "LOG")


def _exp_sum(n):
    """The signs of the terms of ``n`` when it adds EXPs and numbers, at least one EXP
    (``EXP(a) + EXP(-a)``, ``EXP(2a) - 1``), else None."""
    ts = T.terms(n)
    if len(ts) < 2 or not all(x[0] == "num" or (x[0] == "fn" and x[1] == "EXP")
                              for _, x in ts):
        return None
    return [s for s, x in ts] if any(x[0] == "fn" for _, x in ts) else None


def _spelled_tanh(n) -> bool:
    """A tanh written with EXP: a quotient of a difference of EXPs (and numbers) by their
    sum, ``(EXP(2x)-1)/(EXP(2x)+1)`` or ``(EXP(x)-EXP(-x))/(EXP(x)+EXP(-x))``."""
    if n[0] not in ("op", "chain"):
        return False
    num, den = T.factors(n)
    diff = any((s := _exp_sum(f)) is not None and -1.0 in s for f in num)
    total = any((s := _exp_sum(f)) is not None and -1.0 not in s for f in den)
    return diff and total


def _spelled_cosh(n) -> bool:
    """A cosh written with EXP: a sum of two EXPs, ``EXP(x) + EXP(-x)`` (halved or not)."""
    s = _exp_sum(n)
    return s is not None and -1.0 not in s and len(s) == 2 and \
        all(x[0] == "fn" for _, x in T.terms(n))


def functions_of(t) -> set:
    """The functions formula ``t`` calls, with TANH and COSH where it spells them out with
    EXP (the appendix's closed form in terms of e^x), and ATAN where it calls ATAN2: a student
    who writes the definition computes the same vb, yb and tc."""
    fns = set(T.functions(t))
    if fns & {"ATAN2", "ASIN", "ACOS"}:  # ATAN2(1, x), ASIN(x/SQRT(1+x^2)): ATAN(x), radians
        fns.add("ATAN")
    if {"SINH", "COSH"} <= fns and any(_sinh_over_cosh(n) for n in T.nodes(
            t, lambda n: n[0] in ("op", "chain"))):
        fns.add("TANH")                # SINH(x)/COSH(x)
    if "EXP" in fns:
        if T.nodes(t, _spelled_tanh):
            fns.add("TANH")
        if any(T.nodes(x, _spelled_cosh) or T.nodes(x, _one_plus_exp)
               for x in T.nodes(t, _is_log)):
            fns.add("COSH")            # ln cosh x = x + LN((1 + EXP(-2x))/2), overflow-free
    return fns


#: The functions one of which a formula of vb, yb, yc or tc calls, as functions_of finds them
#: (ATAN2, ASIN, ACOS for ATAN; EXP, SINH for TANH and COSH spelled out).
_ITS_FUNCTIONS = frozenset({"TANH", "COSH", "SINH", "ATAN", "ATAN2", "ASIN", "ACOS", "EXP",
                            "LN", "LOG", "LOG10"})


def looked_at(prog, report_sheets) -> dict | None:
    """sheet -> the (row, col) of its formula cells that may call one of _ITS_FUNCTIONS,
    sorted, the report sheets left out; found a column run at a time (the cells of a run of
    one shape share a tree, moved); None for a book without column runs (every cell is
    looked at)."""
    runs = prog.column_runs()
    if runs is None:
        return None

    def keep(run, sid):
        if sid is None:
            return True
        t = prog.tree((run.sheet, run.top, run.col))
        return t is not None and not _ITS_FUNCTIONS.isdisjoint(T.functions(t))
    out: dict = {}
    for sheet, r, c in kept_cells(runs, prog.cells, prog.shape_keys, keep, report_sheets):
        out.setdefault(sheet, []).append((r, c))
    for rcs in out.values():
        rcs.sort()
    return out


def two_logs(t) -> bool:
    """Whether formula ``t`` takes yb's log and yc's: a log of a cosh (or of EXPs) and a log
    of cells with no EXP in it, LN(k vb^2/(mb g) + 1). LN(2) in an overflow-free ln cosh,
    x - LN(2) + LN(1 + EXP(-2x)), is no second log."""
    logs = T.nodes(t, _is_log)
    coshy = [n for n in logs if {"COSH", "EXP"} & set(T.functions(n))]
    plain = [n for n in logs if n not in coshy and T.cells(n)]
    return bool(coshy) and bool(plain)


def _sinh_over_cosh(n) -> bool:
    num, den = T.factors(n)
    return any(f[0] == "fn" and f[1] == "SINH" for f in num) and \
        any(f[0] == "fn" and f[1] == "COSH" for f in den)


def _one_plus_exp(n) -> bool:
    """1 + EXP(x) (in either order): the sum inside an overflow-free ln cosh."""
    s = _exp_sum(n)
    return s is not None and len(s) == 2 and -1.0 not in s and \
        any(x[0] == "num" for _, x in T.terms(n))


def holds(program, x, key) -> bool:
    """Whether formula ``x`` computes result ``key`` inside it (TANH: vb; ATAN: tc)."""
    t = program.tree(x) if x is not None else None
    return t is not None and {"vb": "TANH", "tc": "ATAN"}[key] in functions_of(t)


#: the part's input for each role a label may name (vocabulary.roles_of)
_LABEL_ROLE = {"m0": "mo", "cd": "cd", "rho": "rho", "diameter": "diameter", "mp": "mp",
               "g": "g", "impulse": "impulse", "burn_time": "burn_time"}


def label_overrules(program, cands, inputs) -> None:
    """An input behaviour gave a role its label does not name, while the one role the
    label names is left open (a wrong vb, no square root, makes the impulse respond as
    the propellant would): the label's role, and the vacated role by label again."""
    from ..vocabulary import roles_of
    moved = False
    for role, x in list(inputs.items()):
        named = {_LABEL_ROLE.get(r) for r in roles_of(normalise(label_of(program, x))[0])}
        if not named - {None}:       # a number typed beside the cell that converts it
            named = {_LABEL_ROLE.get(r) for r in roles_of(_converted_label(program, x))}
        named -= {None}
        if len(named) == 1 and role not in named and not named & set(inputs):
            inputs[named.pop()] = inputs.pop(role)
            moved = True
    if moved:
        labelled(program, cands, inputs)


def _converted_label(program, x) -> str:
    """The label words of the one cell that converts ``x`` (B5 = D5/100 beside "Propellant
    mass mp"), else ""."""
    readers = program.readers([x])
    if len(readers) != 1:
        return ""
    y = next(iter(readers))
    m = T.monomial(program.tree(y)) if program.tree(y) is not None else None
    return normalise(label_of(program, y))[0] if m is not None and m[1] == {x: 1.0} else ""


def labelled(program, cands, inputs) -> None:
    """Inputs the first pass left open (the sheet's values far from the assignment's:
    imperial units): their labels, for the second pass to confirm."""
    from ..vocabulary import roles_of
    taken = set(inputs.values())
    for x in cands:
        if x in taken:
            continue
        for role in roles_of(normalise(label_of(program, x))[0]):
            if role == "payload" and "mo" in inputs and "model_mass" not in inputs:
                # a payload too light to move the results much: the launch mass's part
                inputs["model_mass"], inputs["payload"] = inputs.pop("mo"), x
                taken.add(x)
                break
            key = _LABEL_ROLE.get(role)
            if key and key not in inputs:
                inputs[key] = x
                taken.add(x)
                break
