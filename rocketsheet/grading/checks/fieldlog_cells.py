"""How a Field Log's cells are read: the Table 1 column a heading names, a number typed
with its flag in one cell ("82 C"), and the launches behind a helper column (a squared
deviation per launch, summed by the SD's formula)."""

from __future__ import annotations

from ...model.fieldlog import COLUMNS

#: a formula that reads this many cells or more is a statistic, not a launch's helper
STATISTIC_READS = 10
#: the most formula cells one launch's helper is made of (x - mean, its square, ...)
HELPER_CELLS = 8


def leading_number(text):
    import re
    m = re.match(r"^\s*(-?\d+(?:\.\d+)?)\s*[A-Za-z?]", str(text))
    return float(m.group(1)) if m else None


#: the words that name each column in a heading, beyond its label's ("Burn time" is the
#: thrust time); "time" alone names none
HEADING_WORDS = {"thrust_time_s": (("burn",),), "max_speed_mps": (("max", "speed"),),
                 "launch_mass_kg": (("mass",),)}


def column_named(text):
    """The Table 1 column a heading names ("Thrust time (s)": the thrust time), by the most
    words of a column's label it holds; None when it names none, or two equally."""
    import re
    words = set(re.findall(r"[a-z]+", re.sub(r"\(.*?\)", " ", text.lower())))
    best, tie = (0, None), False
    for key, label, _ in COLUMNS:
        for need in ((tuple(w for w in label.lower().split() if w != "time"),)
                     + HEADING_WORDS.get(key, ())):
            if need and set(need) <= words:
                if len(need) > best[0]:
                    best, tie = (len(need), key), False
                elif len(need) == best[0] and key != best[1]:
                    tie = True
    return None if tie else best[1]


def launch_cells(program, data) -> list:
    """The typed launch values behind helper cells, one per helper (dev = x - mean, dev^2,
    each in the launch's row): what a statistic written out by hand sums over; [] where
    some helper reads no one typed number (a statistic's cells, such as the mean, are passed
    through, not taken)."""
    out = []
    for y in data:
        if not program.is_formula(y):
            return []
        found = _typed_behind(program, y)
        if len(found) != 1:
            return []
        out.append(found.pop())
    return out if len(set(out)) == len(out) else []


def _typed_behind(program, y) -> set:
    """The typed cells formula ``y`` is made of, through formulas that are no statistic,
    within HELPER_CELLS formulas (a helper is a few cells; a long chain is no helper)."""
    out, seen, todo = set(), {y}, [y]
    while todo and len(seen) <= HELPER_CELLS:
        for w in program.reads(todo.pop()):
            if not program.is_formula(w):
                out.add(w)
            elif w not in seen and len(program.reads(w)) < STATISTIC_READS:
                seen.add(w)
                todo.append(w)
    return out if not todo else set()
