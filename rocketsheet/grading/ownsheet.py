"""A part that reads an input from the wrong cell (another sheet's, or a cell labelled as
something else) while the cell labelled as that input goes unread: graded on the labelled
input, and the slip named."""

from __future__ import annotations

import re

from ..engine.address import cell_name
from .locate import normalise
from .report import fmt, is_num
from .resolve import ROLE_NAMES, _values
from .roles import Role
from .vocabulary import ROLE_WORDS


#: the roles a sheet's own labelled input may hold while its table reads another sheet's
OWN_SHEET_ROLES = ("g", "rho", "cd", "diameter", "mp", "impulse", "burn_time", "dt")


def own_sheet_inputs(program, labels, sheet, table_cells, rd, base) -> list:
    """(the sheet's own Role, the message naming the slip) of each input the table reads from
    another sheet (Numerical!B11's g of 9.81) while the table's own sheet holds that input
    under its label, read by no formula, with another value (9.8): the table is graded on
    its own sheet's input, and the slip is named."""
    out = []
    texts = {rc: v for rc, v in program.book.constants.get(sheet, {}).items()
             if isinstance(v, str)}
    from .derive import label_of
    from .vocabulary import names
    for key in OWN_SHEET_ROLES:
        have = rd.cells.get(key) or []
        if len(have) != 1 or have[0].cell is None:
            continue
        # on the table's own sheet: a cell labelled as something else (a parachute's
        # diameter) read where the cell labelled as the input goes unread
        here = have[0].cell[0] == sheet
        read_label = label_of(program, have[0].cell)
        if here and (names(key, normalise(read_label)[0]) or
                     key == "mp" and "engine" in read_label.lower()):
            continue            # (the engine's mass for the propellant: tablepart names it)
        rx = re.compile(rf"^(?:{ROLE_WORDS[key]})$")
        found = [((h.sheet, h.row, h.col), h.label)
                 for h in labels.find(sheet, [ROLE_WORDS[key]])]
        # ... and a label in the cell left of a number ("g" is a unit word to the label index)
        found += [((sheet, r, c + 1), t) for (r, c), t in sorted(texts.items())
                  if rx.match(normalise(t)[0])]
        for y, label in found:
            v = program.value(y)
            if y in table_cells or program.is_formula(y) or program.readers([y]) or \
                    not is_num(v) or abs(float(v) - have[0].raw) <= 1e-12 * max(1.0, abs(v)) \
                    or here and not plausible(key, float(v), base):
                continue
            r = Role(key, y, float(v), have[0].factor, have[0].unit, "label", label)
            name = ROLE_NAMES.get(key, key).lower()
            if here:
                out.append((r, f"the table reads {read_label or 'the cell'} "
                            f"({cell_name(*have[0].cell)}, {fmt(have[0].raw)}) as the {name}, "
                            f"while this sheet's {label} ({cell_name(*y)}, {fmt(float(v))}) "
                            "is read by no formula: a wrong input cell; the formulas should "
                            f"refer to {cell_name(*y)}."))
            else:
                out.append((r, f"the table reads {name} from {cell_name(*have[0].cell)} "
                            f"({fmt(have[0].raw)}) while this sheet's own {name} input "
                            f"({cell_name(*y)}) says {fmt(float(v))} and no formula reads it: "
                            "the formulas should refer to this sheet's input."))
            rd.cells[key] = [r]
            rd.decided[key] = "label (this sheet's own input)"
            break
    if out:
        _values(rd, base)
    return out


#: the inputs of a small part a neighbouring cell may be mistaken for
SMALL_PART_ROLES = ("mp", "impulse", "burn_time", "g", "cd", "rho", "diameter")


def plausible(key: str, v: float, base) -> bool:
    """Whether ``v`` may be input ``key`` of a flight like the assignment's ``base``: within
    a factor of 5 of its value (a cell of a table, a 0, a step number is not)."""
    a = {"diameter": base.diameter_m, "mp": base.propellant_mass_kg, "dt": base.dt_s,
         "burn_time": base.burn_time_s, "g": base.g_mps2, "rho": base.air_density_kgm3,
         "cd": base.drag_coefficient, "impulse": base.total_impulse_ns,
         "payload": base.payload_mass_kg}.get(key)
    return a is not None and a > 0 and 0.2 <= v / a <= 5.0


def _labelled_numbers(program, sheet, role, base):
    """(cell, value, label) of each number typed on ``sheet``, in row order, plausible as
    input ``role`` and labelled as it."""
    from .derive import label_of
    from .locate import words
    from .vocabulary import names
    for (r, c), w in sorted(program.book.constants.get(sheet, {}).items()):
        if not is_num(w) or not plausible(role, float(w), base):
            continue
        y = (sheet, r, c)
        label = label_of(program, y)
        if names(role, words(label)):
            yield y, float(w), label


def _unread_labelled(program, sheet, role, base, taken):
    """_labelled_numbers not in ``taken`` and read by no formula."""
    for y, w, label in _labelled_numbers(program, sheet, role, base):
        if y not in taken and not program.readers([y]):
            yield y, w, label


def _role_words(role: str) -> str:
    """An input's name in a sentence ("the propellant mass", "the Cd")."""
    name = ROLE_NAMES.get(role, role)
    return name if role == "cd" else name.lower()


def unread_labelled_inputs(program, inputs: dict, base) -> list:
    """A small part's input read from a cell labelled as something else (Eq 1 reading the
    engine mass where the propellant belongs) while a number on the same sheet, labelled as
    that input, is read by no formula: the input is taken from the labelled cell (so the
    part is judged on it), and (role, the cell read, the labelled cell, the slip in words)
    returned for each."""
    from .derive import label_of
    from .locate import words
    from .vocabulary import names
    out = []
    for role in SMALL_PART_ROLES:
        x = inputs.get(role)
        if x is None or program.is_formula(x) and program.reads(x) or \
                names(role, words(label_of(program, x))):
            continue                # (a formula of no cell, =10.21, is a typed number)
        v = program.value(x)
        if not is_num(v):
            continue
        for y, w, label in _unread_labelled(program, x[0], role, base, set(inputs.values())):
            if w == float(v):
                continue
            name = _role_words(role)
            read = label_of(program, x) or cell_name(*x)
            typed = f"typed as {program.formula(x)}" if program.is_formula(x) else fmt(v)
            out.append((role, x, y, f"the formulas read {read} ({cell_name(*x)}, {typed}) as "
                        f"the {name}, while this sheet's {label} ({cell_name(*y)}, "
                        f"{fmt(w)}) is read by no formula: a wrong input cell; they "
                        f"should refer to {cell_name(*y)}."))
            inputs[role] = y
            break
    out += _unread_payload(program, inputs, base)
    out += _other_sheets_input(program, inputs, base)
    return out


def _unread_payload(program, inputs: dict, base) -> list:
    """A lift-off mass of the model alone (mo = the model's cell) while a payload typed on
    its sheet, labelled so, is read by no formula: the payload is added to the lift-off
    mass the part is judged on, and the slip returned as unread_labelled_inputs's are."""
    x = inputs.get("mo") or inputs.get("model_mass")
    if x is None or "payload" in inputs or "mo" in inputs and not program.is_formula(x):
        return []           # (a lift-off mass typed as one number holds what it holds)
    for y, w, label in _unread_labelled(program, x[0], "payload", base,
                                        set(inputs.values())):
        inputs["model_mass"] = inputs.pop("mo", x)
        inputs["payload"] = y
        return [("payload", x, y, f"the lift-off mass ({cell_name(*x)}, {fmt(program.value(x))}"
                 f") leaves out {label} ({cell_name(*y)}, {fmt(w)}), which no formula reads: "
                 "mo is the model's mass plus the payload.")]
    return []


def _other_sheets_input(program, inputs: dict, base) -> list:
    """An input read from another sheet (the Simplified sheet's propellant in one formula)
    while the part's own sheet, where most of its inputs are, has a number labelled as that
    input, with another value, which the part's other formulas read or no formula reads: the
    input is taken from the own sheet's cell, and the slip returned as
    unread_labelled_inputs's are."""
    from collections import Counter
    from .derive import label_of
    from .locate import words
    from .vocabulary import names
    sheets = Counter(x[0] for x in inputs.values())
    if not sheets:
        return []
    home, n = sheets.most_common(1)[0]
    if n < 3:
        return []
    for role in SMALL_PART_ROLES:
        x = inputs.get(role)
        if x is None or x[0] == home or program.is_formula(x) or not is_num(program.value(x)):
            continue
        v = float(program.value(x))
        for y, w, label in _labelled_numbers(program, home, role, base):
            held = [k for k, z in inputs.items() if z == y]
            if w == v or any(names(k, words(label)) for k in held):
                continue
            for k in held:                   # taken for another input its label is not
                del inputs[k]
            readers = sorted(z for z in program.readers([x]) if z[0] == home)
            by = f"{cell_name(*readers[0])}" if readers else "a formula of this sheet"
            lab = label_of(program, readers[0]) if readers else ""
            inputs[role] = y
            return [(role, x, y, f"{lab + ' (' + by + ')' if lab else by} reads the "
                     f"{_role_words(role)} from {cell_name(*x)} ({fmt(v)}), another sheet's, "
                     f"while this sheet's {label} ({cell_name(*y)}, {fmt(w)}) is "
                     f"{'read by other formulas' if program.readers([y]) else 'read by no formula'}"
                     f": a wrong input cell; it should refer to {cell_name(*y)}.")]
    return []
