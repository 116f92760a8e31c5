"""A shared rare mistake corroborates a partial copy: a class of twelve fingerprints (what
grading/structure.py makes of a workbook: its formula items by part), where two files have
the same few Numerical formulas, too few to be a pair on their own, and fail the same
check with the same wrong value, a population SD no other file of the class computes. A
pasted part carries its original's slips; two teams alike in their formulas and in a slip
nobody else makes are a reason for a person to look.

Three controls: without the shared mistake, with the mistake made by a third file too, and
with the mistake but no formulas alike, no pair is raised."""

from __future__ import annotations

from rocketsheet.grading.similarity import find_pairs

#: what every file of the class has (the template's, the paper's formulas): weighs nothing
COMMON = {f"numerical:common{k}": 1 for k in range(6)} | {f"fieldlog:common{k}": 1
                                                         for k in range(4)}
POPULATION_SD = {"name": "Field Log: Apogee sample SD", "found": 8.47218, "expected": 8.63,
                 "passed": False, "downstream": False}


def _entry(name, own, checks=()):
    """A file whose fingerprint is the class's common items, its own items ``own`` (part
    -> number of formulas of that part no other file has) and the shared ones."""
    columns = dict(COMMON)
    for part, items in own.items():
        columns.update({f"{part}:{it}": 1 for it in items})
    return {"file": name, "sha256": name,
            "report": {"checks": list(checks),
                       "course": {"fingerprint": {"columns": columns, "shapes": {},
                                                  "constants": {}}}}}


def _class(copy_checks, third=False, alike=True):
    """Ten honest files with formulas of their own in every part, and t01 and t02, whose
    Numerical part is the same four formulas when ``alike``."""
    files = [_entry(f"h{k:02d}.xlsx", {"numerical": [f"h{k}n{i}" for i in range(4)],
                                      "fieldlog": [f"h{k}f{i}" for i in range(2)],
                                      "fm": [f"h{k}m{i}" for i in range(5)]},
                    [POPULATION_SD] if third and k == 0 else ())
             for k in range(10)]
    shared = [f"t01n{i}" for i in range(4)]
    files.append(_entry("t01.xlsx", {"numerical": shared, "fieldlog": ["sd-p"],
                                     "fm": [f"t01m{i}" for i in range(5)]}, copy_checks))
    files.append(_entry("t02.xlsx", {"numerical": shared if alike else
                                     [f"t02n{i}" for i in range(4)], "fieldlog": ["sd-p"],
                                     "fm": [f"t02m{i}" for i in range(5)]}, copy_checks))
    return files


def _pair(files):
    return [p for p in find_pairs(files) if {p.a, p.b} == {"t01.xlsx", "t02.xlsx"}]


def test_a_shared_rare_mistake_and_a_part_alike_whole_are_a_pair():
    pairs = _pair(_class([POPULATION_SD]))
    assert len(pairs) == 1 and "same mistake" in pairs[0].kinds
    text = " ".join(pairs[0].evidence)
    assert "Apogee sample SD = 8.47218" in text and "Numerical" in text


def test_the_formulas_alone_are_no_pair():
    assert _pair(_class([])) == []


def test_a_mistake_a_third_file_makes_too_is_no_evidence():
    assert _pair(_class([POPULATION_SD], third=True)) == []


def test_a_shared_mistake_without_formulas_alike_is_no_pair():
    assert _pair(_class([POPULATION_SD], alike=False)) == []
