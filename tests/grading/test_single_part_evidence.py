"""One part alike, alone, is a copy only with enough rare evidence (similarity): two honest
teams can write a dozen small formulas alike, because one habit shapes many of them; a part
pasted from another team carries formulas no one else wrote. Fingerprints are built here
directly (one item per formula, its sheet role in the clear, as grading.structure makes
them)."""

from __future__ import annotations

import math

from rocketsheet.grading import similarity

N = 30
PARTS = ("simplified", "numerical", "fm", "web", "fieldlog")


def _class():
    """N files, each with 10 formulas of its own per part, and the class's common ones."""
    fps = []
    for i in range(N):
        shapes = {f"{p}:common{k}": 1 for p in PARTS for k in range(4)}
        shapes.update({f"{p}:own{i}-{k}": 1 for p in PARTS for k in range(10)})
        fps.append({"columns": {}, "shapes": shapes, "constants": {}})
    return fps


def _give(fps, i, items):
    for it in items:
        fps[i]["shapes"][it] = 1


def _share_habit(fps, part, n, others, stride=3):
    """t00 and t01 write ``n`` formulas of ``part`` alike (in place of their own), each of
    which ``others`` other teams of the class write too."""
    habit = [f"{part}:habit{k}" for k in range(n)]
    for i in (0, 1):
        fps[i]["shapes"] = {k: v for k, v in fps[i]["shapes"].items()
                            if not k.startswith(f"{part}:own")}
        _give(fps, i, habit)
    for k, it in enumerate(habit):
        for j in range(others):
            _give(fps, 2 + (k * stride + j) % 28, [it])


def _pairs(fps):
    entries = [{"file": f"t{i:02d}.xlsx", "sha256": str(i),
                "report": {"course": {"fingerprint": fp}}} for i, fp in enumerate(fps)]
    return {(p.a, p.b): p.kinds for p in similarity.find_pairs(entries)}


def test_one_small_part_alike_by_habit_is_not_a_pair():
    fps = _class()
    # t00 and t01 write all 8 Fehskens-Malewicki formulas the same way; each way is also
    # written by 5 other teams of the class (a habit, not a paste): weight ln(30/7) each
    _share_habit(fps, "fm", 8, 5)
    shared = 8 * math.log(N / 7)
    assert shared < similarity.single_part_evidence(N)       # the case this test is about
    assert ("t00.xlsx", "t01.xlsx") not in _pairs(fps)


def test_one_part_pasted_is_a_pair():
    fps = _class()
    pasted = [f"fm:own0-{k}" for k in range(10)]     # t00's own formulas, nobody else's
    fps[1]["shapes"] = {k: v for k, v in fps[1]["shapes"].items() if not k.startswith("fm:")}
    _give(fps, 1, pasted + [f"fm:common{k}" for k in range(4)])
    assert 10 * math.log(N / 2) >= similarity.single_part_evidence(N)
    assert _pairs(fps).get(("t00.xlsx", "t01.xlsx")) == ("same part formulas",)


def test_two_parts_alike_by_habit_are_a_pair():
    fps = _class()
    for part in ("fm", "web"):
        _share_habit(fps, part, 8, 5)
    assert _pairs(fps).get(("t00.xlsx", "t01.xlsx")) == ("same part formulas",)


def _small_parts_class(own: dict):
    """N files whose parts have ``own[part]`` formulas of their own each; the rest of each
    part is formulas the class shares."""
    fps = _class()
    for fp in fps:
        for part, n in own.items():
            fp["shapes"] = {k: v for k, v in fp["shapes"].items()
                            if not (k.startswith(f"{part}:own") and int(k.rsplit("-", 1)[1]) >= n)}
    return fps


def test_two_small_parts_pasted_together_are_a_pair():
    # A Fehskens-Malewicki sheet with 6 formulas of its own and a Field Log with 2 (the rest
    # is what every team writes), pasted from t00 into t01: neither part alone reaches
    # MIN_PART_ITEMS, both together do, with the weight one part alone would need.
    fps = _small_parts_class({"fm": 6, "fieldlog": 2})
    for part in ("fm", "fieldlog"):
        fps[1]["shapes"] = {k: v for k, v in fps[1]["shapes"].items()
                            if not k.startswith(f"{part}:own")}
        _give(fps, 1, [k for k in fps[0]["shapes"] if k.startswith(f"{part}:own")])
    assert 8 * math.log(N / 2) >= similarity.single_part_evidence(N)
    assert _pairs(fps).get(("t00.xlsx", "t01.xlsx")) == ("same part formulas",)


def test_two_parts_alike_with_less_weight_than_one_part_needs_are_a_pair():
    # Simplified alike in 4 formulas that 1 other team writes too, Fehskens-Malewicki in 4
    # that 6 others write: less rare weight than one part alone needs, more than two parts
    # at once need (two_parts_evidence)
    fps = _small_parts_class({"simplified": 4, "fm": 4})
    for part, others in (("simplified", 1), ("fm", 6)):
        _share_habit(fps, part, 4, others, stride=7)
    shared = 4 * math.log(N / 3) + 4 * math.log(N / 8)
    assert similarity.two_parts_evidence(N) <= shared < similarity.single_part_evidence(N)
    assert _pairs(fps).get(("t00.xlsx", "t01.xlsx")) == ("same part formulas",)


def test_two_small_parts_one_of_them_not_whole_are_not_a_pair():
    # A Field Log alike in its 3 rare formulas, a Simplified sheet in 6 of its 7: with
    # weight enough, but honest teams alike in two parts at once differ somewhere, and a
    # pasted pair of parts does not
    fps = _small_parts_class({"fieldlog": 3, "simplified": 7})
    fps[1]["shapes"] = {k: v for k, v in fps[1]["shapes"].items()
                        if not k.startswith(("fieldlog:own", "simplified:own"))}
    _give(fps, 1, [k for k in fps[0]["shapes"] if k.startswith("fieldlog:own")])
    _give(fps, 1, [f"simplified:own0-{k}" for k in range(6)])     # 6 of 7: 83 % alike
    assert 9 * math.log(N / 2) >= similarity.two_parts_evidence(N)
    assert ("t00.xlsx", "t01.xlsx") not in _pairs(fps)
    _give(fps, 1, ["simplified:own0-6"])           # the seventh alike too: both parts whole
    assert _pairs(fps).get(("t00.xlsx", "t01.xlsx")) == ("same part formulas",)


def test_two_small_parts_alike_in_a_few_habits_are_not_a_pair():
    # Three formulas alike in each of two parts, each written so by 5 other teams as well
    fps = _small_parts_class({"fm": 3, "fieldlog": 3})
    for part in ("fm", "fieldlog"):
        _share_habit(fps, part, 3, 5)
    assert ("t00.xlsx", "t01.xlsx") not in _pairs(fps)


def test_two_students_of_one_name_in_two_teams_are_not_a_pair(tmp_path):
    """A roster can hold two students of one name, one in each team: each file last saved
    by its own team's member is no evidence. The same name saving the other team's file,
    where only one team has such a member, still is."""
    from rocketsheet.grading.roster import load_roster
    from rocketsheet.model.presets import paper_scenario
    (tmp_path / "teams.csv").write_text(
        "team,name,members\n"
        "t01,A,Owen Patel;Ruth Haddad\nt02,B,Liam Lopez;Owen Patel\nt03,C,Nia Moreau\n",
        encoding="utf-8")
    roster = load_roster(tmp_path / "teams.csv", paper_scenario())

    def entry(name, team, saved_by):
        return {"file": name, "sha256": name, "report": {"course": {
            "roster": {"team": team}, "metadata": {"last_modified_by": saved_by}}}}
    both = [entry("a.xlsx", "t01", "Owen Patel"), entry("b.xlsx", "t02", "Owen Patel")]
    assert similarity.find_pairs(both, roster) == []
    assert similarity.find_pairs(both) != []             # without a roster: evidence
    other = [entry("a.xlsx", "t01", "Owen Patel"), entry("c.xlsx", "t03", "Owen Patel")]
    assert [p.kinds for p in similarity.find_pairs(other, roster)] == [("same last saved by",)]


def test_a_large_part_pasted_with_a_common_part_is_a_pair():
    # t01 pastes t00's Numerical sheet, 8 formulas that 3 other teams write too, and its
    # Field Log, which is the class's common way but for one formula of t00's own: the
    # Numerical sheet alone weighs less than one part alone needs, with the Field Log's one
    # rare formula it is enough, and both parts are alike whole
    fps = _small_parts_class({"numerical": 8, "fieldlog": 1})
    _share_habit(fps, "numerical", 8, 3)
    _give_field_log(fps)
    big = 8 * math.log(N / 5)
    assert big < similarity.single_part_evidence(N) <= big + math.log(N / 2)
    assert _pairs(fps).get(("t00.xlsx", "t01.xlsx")) == ("same part formulas",)


def test_a_large_part_alike_with_a_common_part_not_whole_is_not_a_pair():
    # the same, but t01's Field Log keeps its own rare formula beside t00's: not whole
    fps = _small_parts_class({"numerical": 8, "fieldlog": 1})
    _share_habit(fps, "numerical", 8, 3)
    _give(fps, 1, ["fieldlog:own0-0"])
    assert ("t00.xlsx", "t01.xlsx") not in _pairs(fps)
    _give_field_log(fps)                     # its own formula gone: both parts whole
    assert _pairs(fps).get(("t00.xlsx", "t01.xlsx")) == ("same part formulas",)


def _give_field_log(fps):
    """t01's Field Log made t00's: t00's one rare formula in place of its own."""
    fps[1]["shapes"] = {k: v for k, v in fps[1]["shapes"].items()
                        if not k.startswith("fieldlog:own")}
    _give(fps, 1, ["fieldlog:own0-0"])


def test_two_parts_whole_with_one_rare_row_each_are_a_pair():
    # t01 pastes t00's Web Numerical sheet (5 formulas of its own) and its Field Log, whose
    # one rare formula is a statistics row of 11 cells (a copied STDEVP row): neither part
    # reaches MIN_PART_ITEMS, the Field Log has one formula, and together they weigh over
    # half as much again as one part alone needs
    fps = _small_parts_class({"web": 5, "fieldlog": 0})
    fps[0]["shapes"]["fieldlog:row0"] = 11          # one shape filled along a row
    for part in ("web", "fieldlog"):
        fps[1]["shapes"] = {k: v for k, v in fps[1]["shapes"].items()
                            if not k.startswith((f"{part}:own", f"{part}:row"))}
    _give(fps, 1, [k for k in fps[0]["shapes"] if k.startswith("web:own")])
    fps[1]["shapes"]["fieldlog:row0"] = 11
    rare = math.log(N / 2)
    row = rare * (1 + math.log2(11))
    assert row >= similarity.two_parts_evidence(N) and 5 * rare >= similarity.two_parts_evidence(N)
    assert row + 5 * rare >= similarity.TWO_WHOLE_PARTS * similarity.single_part_evidence(N)
    assert _pairs(fps).get(("t00.xlsx", "t01.xlsx")) == ("same part formulas",)


def test_one_heavy_part_and_a_stray_formula_are_not_a_pair():
    # a Field Log row alike (a habit of the class's few) and one rare formula alike in the
    # Web Numerical sheet, each part whole: the second part weighs less than two parts at once
    # need, so it corroborates nothing
    fps = _small_parts_class({"web": 1, "fieldlog": 0})
    for i in (0, 1):
        fps[i]["shapes"]["fieldlog:row0"] = 11
    fps[1]["shapes"] = {k: v for k, v in fps[1]["shapes"].items() if not k.startswith("web:own")}
    _give(fps, 1, ["web:own0-0"])
    assert math.log(N / 2) < similarity.two_parts_evidence(N)
    assert ("t00.xlsx", "t01.xlsx") not in _pairs(fps)


def _saved(fps, stamps):
    """The pairs of the class with each file saved by its own student at ``stamps[i]`` (a day
    of its own where not given)."""
    entries = []
    for i, fp in enumerate(fps):
        meta = {"last_modified_by": f"Student {i}",
                "modified": stamps.get(i, f"2026-11-{i + 1:02d}T10:{i:02d}:{i + 7:02d}Z")}
        entries.append({"file": f"t{i:02d}.xlsx", "sha256": str(i),
                        "report": {"course": {"fingerprint": fp, "metadata": meta}}})
    return {(p.a, p.b): p.kinds for p in similarity.find_pairs(entries)}


def test_one_save_time_to_the_second_is_evidence_and_to_the_minute_alone_is_not():
    fps = _class()
    # two teams' files saved at the same second: one file re-saved as the other
    assert _saved(fps, {0: "2026-11-10T06:08:17Z", 1: "2026-11-10T06:08:17Z"}).get(
        ("t00.xlsx", "t01.xlsx")) == ("same save time",)
    # ... at the same minute of a clock that keeps no seconds: chance, not evidence alone
    assert ("t00.xlsx", "t01.xlsx") not in _saved(
        fps, {0: "2026-11-10T06:08:00Z", 1: "2026-11-10T06:08:00Z"})
