"""What a class's records say when a student tries to bend them: LMS ids, held scores, Moodle's
worksheet, hidden expected values, page names, pages that cannot be drawn, one line per line,
Gradescope's submitter, a result reused by content."""

from __future__ import annotations

import csv
import json
import re
import shutil
from pathlib import Path

import pytest

from conftest import run_cli
from course_files import SECRET, roster_text
from rocketsheet.grading import course, feedback, gradescope, lms
from rocketsheet.grading.roster import parse_roster
from rocketsheet.model.presets import paper_scenario

#: The headers Moodle's worksheet upload requires (importgradeslib.php: get_string('recordid',
#: 'assign'), get_string('grade'), get_string('lastmodifiedgrade', 'assign') in English).
MOODLE_REQUIRED = ("Identifier", "Grade", "Last modified (grade)")
#: Moodle's userdate() with langconfig's strftimedaydatetime, "%A, %d %B %Y, %I:%M %p", as
#: the worksheet download writes it and strtotime() reads it back.
MOODLE_DATE = re.compile(r"^(Mon|Tues|Wednes|Thurs|Fri|Satur|Sun)day, \d\d (January|February|"
                         r"March|April|May|June|July|August|September|October|November|"
                         r"December) \d{4}, \d\d:\d\d [AP]M$")


#: On the worker of test_course, whose roster build (conftest.roster3_files) it shares.
pytestmark = pytest.mark.xdist_group("roster3")


@pytest.fixture(scope="module")
def keys(tmp_path_factory, roster3_files):
    """The three teams' roster with each team's student ids, the secret, and the teams'
    templates and keys as ``build --roster --key`` writes them (the student ids change none
    of their bytes: conftest.roster3_files's build, copied)."""
    out = tmp_path_factory.mktemp("keys3")
    roster_csv = out / "teams.csv"
    text = roster_text(3).splitlines()
    text[0] += ",student_ids"
    text[1:] = [line + f",{1000 + i};{2000 + i}" for i, line in enumerate(text[1:], start=1)]
    roster_csv.write_text("\n".join(text) + "\n")
    (out / "secret").write_bytes(SECRET)
    parse_roster(roster_csv.read_text(), paper_scenario())    # the roster the CLI reads parses
    shutil.copytree(roster3_files, out, dirs_exist_ok=True)
    return out


def _roster_args(keys: Path) -> list[str]:
    return ["--roster", str(keys / "teams.csv"), "--secret-file", str(keys / "secret")]


# -- LMS ids ----------------------------------------------------------------------------------

def test_in_a_moodle_folder_the_folders_id_wins_and_a_claim_is_listed(tmp_path):
    victim = tmp_path / "Victim Student_1234_assignsubmission_file_"
    mallory = tmp_path / "Mallory Evil_5678_assignsubmission_file_"
    victim.mkdir()
    mallory.mkdir()
    (victim / "rocket.xlsx").write_text("x")
    planted = mallory / "Victim Student_1234_assignsubmission_file_rocket.xlsx"
    planted.write_text("x")
    chosen, notes, unknown = lms.pick_newest("moodle", [victim / "rocket.xlsx", planted])
    assert chosen == {"1234": victim / "rocket.xlsx", "5678": planted} and not unknown
    assert any("claims participant 1234" in n and "counted for 5678" in n for n in notes)


# -- held for review --------------------------------------------------------------------------

def _gradescope(keys: Path, tmp_path: Path, upload: str, submitter: str, *extra: str) -> dict:
    root = tmp_path / "autograder"
    sub = root / "submission"
    sub.mkdir(parents=True)
    shutil.copy(keys / "keys" / upload, sub / upload)
    (root / "submission_metadata.json").write_text(json.dumps(
        {"users": [{"email": "x@example.org", "id": 99, "name": "X", "sid": submitter}]}))
    results = root / "results" / "results.json"
    r = run_cli("grade", "--gradescope", "--submission-dir", str(sub), "--results",
                str(results), *_roster_args(keys), *extra)
    assert r.returncode == 0, r.stderr
    return json.loads(results.read_text())


@pytest.mark.slow
def test_gradescope_a_key_of_another_team_is_held_at_zero_with_the_reason(keys, tmp_path):
    """Team t01's student (id 1001) uploads team t02's key, named t02.xlsx."""
    r = _gradescope(keys, tmp_path / "a", "t02.xlsx", "1001")
    assert r["score"] == 0.0
    held = [t for t in r["tests"] if t["name"] == "Held for review"]
    assert held and held[0]["visibility"] == "hidden" and "t02" in held[0]["output"]
    assert "held for review" in r["output"]
    # the instructor's option: a plain failed check, the score stands (the key's own: 100)
    r = _gradescope(keys, tmp_path / "b", "t02.xlsx", "1001", "--plain-integrity")
    assert r["score"] == 100.0 and not [t for t in r["tests"] if t["name"] == "Held for review"]
    # t02's own student: full marks
    r = _gradescope(keys, tmp_path / "c", "t02.xlsx", "2002")
    assert r["score"] == 100.0


@pytest.mark.slow
def test_gradescope_without_a_roster_grades_and_ignores_the_metadata(keys, tmp_path):
    sub = tmp_path / "submission"
    sub.mkdir()
    shutil.copy(keys / "keys" / "t01.xlsx", sub / "rocket.xlsx")
    results = tmp_path / "results.json"
    r = run_cli("grade", "--gradescope", "--submission-dir", str(sub), "--results",
                str(results))
    assert r.returncode == 0, r.stderr
    assert json.loads(results.read_text())["score"] == 100.0


@pytest.mark.slow
def test_moodle_worksheet_holds_a_failed_token_blank_with_the_reason(keys, tmp_path):
    cls = tmp_path / "class"
    cls.mkdir()
    shutil.copy(keys / "keys" / "t01.xlsx", cls / "Ann Lee_1001_assignsubmission_file_t01.xlsx")
    shutil.copy(keys / "keys" / "t03.xlsx", cls / "Bob Ray_2002_assignsubmission_file_t03.xlsx")
    r = run_cli("grade", str(cls), "-o", str(tmp_path / "g.csv"), "--lms", "moodle",
                "--points", "10", *_roster_args(keys))
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader((tmp_path / "moodle-grades.csv").open(encoding="utf-8")))
    assert set(MOODLE_REQUIRED) <= set(rows[0])
    by = {row["Identifier"]: row for row in rows}
    assert set(by) == {"Participant 1001", "Participant 2002"}
    assert by["Participant 1001"]["Grade"] == "10.00"
    assert by["Participant 2002"]["Grade"] == ""                  # t02's student, t03's key
    assert by["Participant 2002"]["Feedback comments"].startswith("Held for review: ")
    assert "t03" in by["Participant 2002"]["Feedback comments"]
    for row in rows:
        assert MOODLE_DATE.match(row["Last modified (grade)"]), row
        assert MOODLE_DATE.match(row["Last modified (submission)"]), row
        assert row["Maximum Grade"] == "10.00"


# -- pages ------------------------------------------------------------------------------------

def test_page_names_are_unique_and_bounded():
    files = [Path("s2/rocket.xlsx"), Path("s3/rocket-2.xlsx"), Path("s3/rocket.xlsx"),
             Path("a" * 200 + "x" * 45 + ".xlsx"), Path("a" * 200 + "y" * 45 + ".xlsx"),
             Path("summary.html")]
    names = course.page_names(files)
    assert len({n.lower() for n in names}) == len(files)
    assert names[1] == "rocket-2.xlsx"
    assert all(len((n + ".html").encode()) < 200 for n in names)


def test_no_expected_hides_the_reference_flight_in_the_charts():
    d = {"file": "x.xlsx", "passed": False, "score": 40, "checks": [],
         "course": {"series": {
             "found": {"time_s": [0, 1, 2], "height_m": [0, 40, 60], "speed_mps": [0, 30, 5]},
             "reference": {"time_s": [0, 1, 2], "height_m": [0, 57.15, 114.3],
                           "speed_mps": [0, 50, 1], "apogee_m": 114.3}}}}
    shown = feedback.feedback_html(d)
    hidden = feedback.feedback_html(d, no_expected=True)
    assert "reference" in shown and 'stroke="#1f5fa8"' in shown
    assert "reference" not in hidden and 'stroke="#1f5fa8"' not in hidden
    assert "114" not in hidden and "114" not in feedback.feedback_text(d, no_expected=True)


@pytest.mark.parametrize("bad", [1e308, -1e308, float("inf"), float("nan"), 1e-320, 5e-324])
def test_a_chart_of_any_student_numbers_is_drawn_or_left_out_never_raises(bad):
    d = {"file": "x.xlsx", "course": {"series": {"found": {
        "time_s": [0, 0.05, 0.1, bad], "height_m": [0, bad, 3, bad],
        "speed_mps": [bad, bad, bad, bad]}}}}
    page = feedback.feedback_html(d)
    assert not re.search(r"\b(nan|inf)\b", page, re.I)          # no coordinate lost
    if abs(bad) > 1e300 and abs(bad) != float("inf"):
        assert "off the scale, ringed" in page
    if not abs(bad) < float("inf"):
        assert "not finite, left out" in page


def test_every_page_summary_and_export_is_written_when_one_page_fails(tmp_path, monkeypatch):
    files = [tmp_path / "a_1_assignsubmission_file_a.xlsx",
             tmp_path / "b_2_assignsubmission_file_b.xlsx"]
    for f in files:
        f.write_text("x")
    reports = [feedback.error_report(str(files[0]), "empty"),
               {"file": str(files[1]), "passed": True, "score": 100, "checks": []}]
    real = feedback.feedback_html

    def broken(d, no_expected=False):
        if d.get("score") == 100:
            raise OverflowError("injected by the test")
        return real(d, no_expected)
    monkeypatch.setattr(feedback, "feedback_html", broken)
    out = course.BatchOutputs(tmp_path / "fb", lms="moodle", lms_output=tmp_path / "m.csv")
    text = out(files, [{}, {}], reports)
    assert sorted(p.name for p in (tmp_path / "fb").iterdir()) == sorted(
        [f"{f.name}.{e}" for f in files for e in ("html", "txt")] + ["summary.html",
                                                                     "summary.txt"])
    assert len(list(csv.reader((tmp_path / "m.csv").open()))) == 3
    assert len(out.failed) == 1 and "not written" in text


def test_a_file_name_with_a_newline_stays_on_one_line(tmp_path):
    cls = tmp_path / "class"
    cls.mkdir()
    (cls / "Mal_77_assignsubmission_file_a.xlsx").write_text("x")
    (cls / "x\nParticipant 1234 FORGED LINE.xlsx").write_text("x")
    r = run_cli("grade", str(cls), "-o", str(tmp_path / "g.csv"), "--lms", "moodle",
                "--feedback", str(tmp_path / "fb"))
    assert r.returncode == 0, r.stderr
    for text in (r.stdout, (tmp_path / "fb" / "summary.txt").read_text()):
        assert not [ln for ln in text.splitlines() if ln.startswith("Participant 1234")], text
    assert "FORGED LINE" in r.stdout                    # listed, on its own line's tail


def test_a_result_reused_by_content_names_its_own_file(tmp_path):
    cls = tmp_path / "class"
    cls.mkdir()
    (cls / "first.xlsx").write_bytes(b"")
    out = tmp_path / "g.csv"
    assert run_cli("grade", str(cls), "-o", str(out), "--no-copies").returncode == 0
    (cls / "second.xlsx").write_bytes(b"")                 # the same sha256
    r = run_cli("grade", str(cls), "-o", str(out), "--no-copies")
    assert "(2 already graded, skipped)" in r.stdout, r.stdout
    rows = {Path(x["file"]).name: x for x in csv.DictReader(out.open())}
    assert "second.xlsx" in rows["second.xlsx"]["error"], rows
    assert "first.xlsx" not in rows["second.xlsx"]["error"], rows


def test_long_colliding_names_get_their_own_rows_and_pages(tmp_path):
    cls = tmp_path / "class"
    cls.mkdir()
    for tail in ("x", "y"):
        (cls / ("n" * 200 + tail * 40 + ".xlsx")).write_bytes(b"")
    (cls / "s2").mkdir()
    (cls / "s3").mkdir()
    for p in ("s2/rocket.xlsx", "s3/rocket-2.xlsx", "s3/rocket.xlsx"):
        (cls / p).write_bytes(b"")
    r = run_cli("grade", str(cls), "-o", str(tmp_path / "g.csv"), "--feedback",
                str(tmp_path / "fb"), "--no-copies")
    assert r.returncode == 0, r.stderr
    assert len(list(csv.DictReader((tmp_path / "g.csv").open()))) == 5
    assert len(list((tmp_path / "fb").glob("*.html"))) == 5 + 1


@pytest.mark.slow
def test_gradescope_runs_under_the_time_limit_of_grade(tmp_path):
    import time

    import hostile
    sub = tmp_path / "submission"
    sub.mkdir()
    hostile.distinct_formulas(sub)                   # several seconds of evaluation
    results = tmp_path / "results.json"
    t0 = time.monotonic()
    r = run_cli("grade", "--gradescope", "--submission-dir", str(sub), "--results",
                str(results), "--timeout", "1")
    assert r.returncode == 0, r.stderr
    assert time.monotonic() - t0 < 30
    out = json.loads(results.read_text())
    assert out["score"] == 0.0 and "timed out after 1 s" in out["output"], out


def _luminance(hex_colour: str) -> float:
    """WCAG 2.x relative luminance of #rrggbb."""
    def channel(c: int) -> float:
        s = c / 255
        return s / 12.92 if s <= 0.04045 else ((s + 0.055) / 1.055) ** 2.4
    r, g, b = (int(hex_colour[i:i + 2], 16) for i in (1, 3, 5))
    return 0.2126 * channel(r) + 0.7152 * channel(g) + 0.0722 * channel(b)


def _contrast(a: str, b: str) -> float:
    la, lb = sorted((_luminance(a), _luminance(b)), reverse=True)
    return (la + 0.05) / (lb + 0.05)


def test_pages_have_a_main_landmark_a_phone_viewport_and_aa_contrast():
    d = {"file": "x.xlsx", "passed": False, "score": 40, "checks": [{"name": "N: a"}],
         "course": {"held": "Roster: integrity token: another team's",
                    "series": {"found": {"time_s": [0, 1, 2], "height_m": [0, 1e308, 3],
                                         "speed_mps": [0, 1, 0]},
                               "reference": {"time_s": [0, 1, 2], "height_m": [0, 2, 4],
                                             "speed_mps": [0, 2, 0]}}}}
    page = feedback.feedback_html(d)
    assert page.count("<main>") == 1 and page.count("</main>") == 1
    assert 'name="viewport" content="width=device-width, initial-scale=1"' in page
    css = page[page.index("<style>"):page.index("</style>")]
    badges = {k: re.search(rf"\.{k}{{background:(#[0-9a-f]{{6}})}}", css).group(1)
              for k in ("pass", "fail", "error")}
    for colour in badges.values():                     # white bold text on the badge
        assert _contrast("#ffffff", colour) >= 4.5, colour
    text = re.search(r"body{[^}]*color:(#[0-9a-f]{3,6})", css).group(1)
    text = "#" + "".join(c * 2 for c in text[1:]) if len(text) == 4 else text
    assert _contrast(text, "#ffffff") >= 4.5
    meta = re.search(r"\.meta{color:(#[0-9a-f]{6})}", css).group(1)
    assert _contrast(meta, "#ffffff") >= 4.5
    for colour in set(re.findall(r'(?:stroke|fill)="(#[0-9a-f]{6})"', page)) - {"#dddddd"}:
        if colour not in ("#444444",):                  # lines and text drawn on white
            assert _contrast(colour, "#ffffff") >= 3.0, colour
    assert re.search(r'font-size="(\d+)"', page) and min(
        int(x) for x in re.findall(r'font-size="(\d+)"', page)) >= 14  # 12 px at 390 px
