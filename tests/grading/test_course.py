"""The course: per-team workbooks, integrity tokens, feedback pages, LMS grades, copies.

Expected numbers are computed here independently (HMAC with hashlib, apogee ordering by mass)
or come from the documented formats of Gradescope, Canvas and Moodle.
"""

from __future__ import annotations

import re

import csv
import hashlib
import hmac
import io
import json
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path

import pytest

from course_files import SECRET, patch_zip, roster_text
from rocketsheet.grading import (charts, feedback, gradescope, integrity, lms, page,
                                 similarity, summary)
from rocketsheet.errors import RosterError, SecretError
from rocketsheet.grading.roster import build_roster, parse_roster
from rocketsheet.grading.submission import CourseOptions, check_submission, submission_json
from rocketsheet.model.presets import paper_scenario

BASE = paper_scenario()

#: Most tests read the roster build (three teams, templates and keys: seconds), which
#: test_course_records shares (conftest.roster3_files): one xdist group, built once.
pytestmark = [pytest.mark.slow, pytest.mark.xdist_group("roster3")]


@pytest.fixture(scope="module")
def small(roster3_files):
    """Three teams: the roster, and the folder of their templates and keys (read only)."""
    return parse_roster(roster_text(3), BASE), roster3_files


# -- tokens and roster ------------------------------------------------------------------------

def test_token_is_hmac_sha256_of_team_inputs_and_assignment():
    inputs = {"numerical": {"rest_mass_kg": 0.235}}
    msg = json.dumps({"v": 1, "team": "t01", "assignment": "a1", "inputs": inputs},
                     sort_keys=True, separators=(",", ":")).encode()
    expected = "rs1:" + hmac.new(SECRET, msg, hashlib.sha256).hexdigest()
    assert integrity.make_token(SECRET, "t01", inputs, "a1") == expected
    assert integrity.make_token(SECRET, "t02", inputs, "a1") != expected
    assert integrity.make_token(SECRET, "t01", inputs, "a2") != expected
    assert integrity.make_token(SECRET, "t01", {"numerical": {"rest_mass_kg": 0.236}},
                                "a1") != expected


def test_secret_from_file_or_environment(tmp_path):
    f = tmp_path / "secret"
    f.write_bytes(SECRET + b"\n")
    assert integrity.load_secret(f) == SECRET
    assert integrity.load_secret(None, {"ROCKETSHEET_SECRET": "x" * 20}) == b"x" * 20
    with pytest.raises(SecretError, match="a course secret is needed"):
        integrity.load_secret(None, {})
    with pytest.raises(SecretError, match="too short: 5 bytes"):
        integrity.load_secret(None, {"ROCKETSHEET_SECRET": "short"})


@pytest.mark.parametrize("text, message", [
    ("team,name,rest_mass\nt1,A,0.2\n", "unknown column 'rest_mass'"),
    ("team\nt1\n", "no 'name' column"),
    ("team,name\n../x,A\n", "team id '../x' must be"),
    ("team,name\nt1,A\nT1,B\n", "team T1 appears twice"),
    ("team,name,rest-mass\nt1,A,heavy\n", "rest-mass must be a number in kg"),
    ("team,name,rest-mass\nt1,A,5\n", "does not leave the pad"),
])
def test_bad_rosters_say_why(text, message):
    with pytest.raises(RosterError, match=message.replace("(", r"\(").replace(".", r"\.")):
        parse_roster(text, BASE)


def test_roster_overrides_every_method(small):
    roster, _ = small
    s = roster.scenario(roster.get("t02"))
    assert s.simplified.rest_mass_kg == s.numerical.rest_mass_kg == 0.206
    assert s.web_numerical.drag_coefficient == 0.82
    # what the roster does not override stays the paper's (Figure 22: 17 N-s, Bt 1.65 s)
    assert s.simplified.total_impulse_ns == BASE.simplified.total_impulse_ns


@pytest.mark.slow
def test_each_key_is_100_against_its_own_team(small):
    roster, out = small
    for t in roster.teams:
        rep, extras = check_submission(out / "keys" / f"{t.team}.xlsx",
                                       options=CourseOptions(roster, SECRET))
        assert rep.score() == 100.0, [c.message for c in rep.failed]
        assert extras["roster"]["token"] == "ok"
        assert extras["roster"]["team_from"] == "file name"


@pytest.mark.slow
def test_another_teams_key_reports_the_input_changes_and_token(small):
    roster, out = small
    rep, extras = check_submission(out / "keys" / "t01.xlsx",
                                   options=CourseOptions(roster, SECRET, team="t02"))
    assert not rep.passed          # the roster checks fail the verdict (grading/rubric.py)
    changes = {(c["sheet"], c["input"]): (c["found"], c["expected"])
               for c in extras["roster"]["input_changes"]}
    assert changes[("Numerical", "rest_mass_kg")] == (0.203, 0.206)
    assert changes[("Numerical", "drag_coefficient")] == (0.81, 0.82)
    assert extras["roster"]["token"] == "other team"
    token = next(c for c in rep.checks if c.name == "Roster: integrity token")
    assert not token.passed and "belongs to team t01, not team t02" in token.message


@pytest.mark.slow
def test_swapped_altered_and_missing_tokens(small, tmp_path):
    roster, out = small
    key = out / "keys" / "t01.xlsx"
    own, other = roster.token(SECRET, roster.get("t01")), roster.token(SECRET, roster.get("t02"))
    swapped = patch_zip(key, tmp_path / "t01.xlsx", parts={
        "docProps/custom.xml": (own, other), "xl/workbook.xml": (own, other)})
    _, ex = check_submission(swapped, options=CourseOptions(roster, SECRET))
    assert (ex["roster"]["token"], ex["roster"]["token_team"]) == ("other team", "t02")
    altered_token = own[:-1] + ("0" if own[-1] != "0" else "1")
    altered = patch_zip(key, tmp_path / "a" / "t01.xlsx" if (tmp_path / "a").mkdir() is None
                        else None, parts={"docProps/custom.xml": (own, altered_token)})
    _, ex = check_submission(altered, options=CourseOptions(roster, SECRET))
    assert ex["roster"]["token"] == "altered"
    (tmp_path / "m").mkdir()
    missing = patch_zip(key, tmp_path / "m" / "t01.xlsx", parts={
        "docProps/custom.xml": (own, ""), "xl/workbook.xml": (f'"{own}"', '""')})
    rep, ex = check_submission(missing, options=CourseOptions(roster, SECRET))
    assert ex["roster"]["token"] == "missing"
    assert any("no integrity token" in c.message for c in rep.failed)


def test_template_carries_team_and_token_where_students_do_not_edit(small):
    from openpyxl import load_workbook
    roster, out = small
    wb = load_workbook(out / "t03.xlsx")
    assert wb.custom_doc_props[integrity.PROP_TEAM].value == "t03"
    assert wb.custom_doc_props[integrity.PROP_TOKEN].value == roster.token(SECRET,
                                                                           roster.get("t03"))
    assert wb.defined_names[integrity.NAME_TOKEN].hidden


@pytest.mark.slow
def test_reused_workbook_is_the_fresh_build_byte_for_byte(tmp_path):
    """Two teams whose tables have the same length: the workbook built once and given the
    second team's inputs is what a fresh build of that team writes (parts compared, the save
    time aside)."""
    import zipfile

    from rocketsheet.grading.roster import plan_builds, table_lengths
    header, t2 = "team,name,payload-mass,drag-coefficient\n", "t2,B,0.0111,0.951\n"
    roster = parse_roster(header + "t1,A,0.011,0.95\n" + t2, BASE)
    a, b = (table_lengths(roster.scenario(t)) for t in roster.teams)
    assert a == b and set(plan_builds(roster).values()) == {"t1"}
    build_roster(roster, tmp_path / "reused", SECRET, keys=True)
    # the fresh build of t2 alone (t1's fresh files are t1's reused ones: never compared)
    build_roster(parse_roster(header + t2, BASE), tmp_path / "fresh", SECRET, keys=True,
                 reuse=False)
    for rel in ("t2.xlsx", "keys/t2.xlsx"):
        with zipfile.ZipFile(tmp_path / "reused" / rel) as x, \
                zipfile.ZipFile(tmp_path / "fresh" / rel) as y:
            assert x.namelist() == y.namelist()
            for n in x.namelist():
                if n != "docProps/core.xml":   # openpyxl's second save adds the sheet's
                    # outline level (0, or 1 on the Flights sheet's grouped columns)
                    def norm(b):
                        return re.sub(rb' outlineLevelCol="\d+"', b"", b)
                    assert norm(x.read(n)) == norm(y.read(n)), (rel, n)


def test_build_refuses_to_overwrite(small):
    from rocketsheet.errors import OutputExists
    roster, out = small
    with pytest.raises(OutputExists, match="use --force"):
        build_roster(roster, out, SECRET, keys=True)


# -- feedback pages ---------------------------------------------------------------------------

class _Tags(HTMLParser):
    VOID = {"meta", "br", "hr", "img", "input", "link", "line", "rect", "polyline", "path"}

    def __init__(self):
        super().__init__()
        self.stack, self.tags, self.errors, self.text = [], [], [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))
        if tag not in self.VOID:
            self.stack.append(tag)

    def handle_startendtag(self, tag, attrs):
        self.tags.append((tag, dict(attrs)))

    def handle_endtag(self, tag):
        if tag in self.VOID:
            return
        if not self.stack or self.stack[-1] != tag:
            self.errors.append(f"unbalanced </{tag}> (open: {self.stack[-3:]})")
        else:
            self.stack.pop()

    def handle_data(self, data):
        self.text.append(data)


def parse_page(text: str) -> _Tags:
    p = _Tags()
    p.feed(text)
    p.close()
    assert not p.errors and not p.stack, (p.errors, p.stack)
    return p


HOSTILE = '<script>alert(1)</script><img src=x onerror=alert(2)>=HYPERLINK("http://x")'


def _report(small, tmp_path, name="t02.xlsx", hostile=True):
    roster, out = small
    f = tmp_path / name
    patch_zip(out / "keys" / "t01.xlsx", f,
              strings={"Answer key": HOSTILE.replace("&", "&amp;").replace("<", "&lt;")
                       .replace(">", "&gt;")} if hostile else None)
    rep, extras = check_submission(f, options=CourseOptions(roster, SECRET))
    return submission_json(rep, extras)


@pytest.mark.slow
def test_feedback_page_is_self_contained_escaped_and_has_the_charts(small, tmp_path):
    d = _report(small, tmp_path)
    assert d["programmer"] == HOSTILE
    page = feedback.feedback_html(d)
    p = parse_page(page)
    names = [t for t, _ in p.tags]
    assert "script" not in names and "img" not in names
    assert HOSTILE in "".join(p.text)          # shown as text, not run
    assert names.count("svg") == 2 and names.count("polyline") >= 4
    for tag, attrs in p.tags:                   # nothing to fetch
        assert not any(k in ("src", "href") for k in attrs), (tag, attrs)
    csp = [a for t, a in p.tags if t == "meta" and a.get("http-equiv")]
    assert "default-src 'none'" in csp[0]["content"]
    text = "".join(p.text)
    assert "FAIL" in text and "belongs to team t01, not team t02" in text
    assert "Numerical!B6" in text and "0.206" in text   # the team's own value, expected


@pytest.mark.slow
def test_no_expected_hides_expected_values(small, tmp_path):
    d = _report(small, tmp_path, hostile=False)
    page = feedback.feedback_html(d, no_expected=True)
    text = "".join(parse_page(page).text)
    assert "Expected" not in text and "0.206" not in text
    assert "0.203" in text                              # what was found stays
    plain = feedback.feedback_text(d, no_expected=True)
    assert "0.206" not in plain and "expected" not in plain.lower().replace("expected.", "")


def test_svg_chart_scales_points_into_the_plot():
    svg = charts.svg_line_chart("t", "x", "y", [
        {"name": "a", "xs": [0, 1, 2], "ys": [0, 50, 100], "color": "#000"}], 600, 300)
    pts = svg.split('points="')[1].split('"')[0].split()
    xs = [float(p.split(",")[0]) for p in pts]
    ys = [float(p.split(",")[1]) for p in pts]
    assert xs[0] == 64 and xs[-1] == 600 - 16          # left and right edges of the plot
    assert ys[0] == 300 - 48 and ys[-1] == 52           # bottom and top
    assert charts.nice_ticks(0, 107) == [0, 25, 50, 75, 100, 125]


def test_class_pass_rates_count_every_file():
    reports = [{"checks": [{"name": "A", "passed": True}, {"name": "B", "passed": False},
                           {"name": "B", "passed": True}]},
               {"checks": [{"name": "A", "passed": True}]},           # B not reached
               {"checks": [], "errors": ["unreadable"]}]              # fails everything
    assert summary.check_pass_rates(reports) == [("B", 0, 2, 1), ("A", 2, 1, 0)]


@pytest.mark.slow
def test_grade_feedback_on_a_mixed_folder_renders_in_chromium(small, tmp_path, chromium,
                                                               poppler):
    from click.testing import CliRunner

    from rocketsheet.cli import cli
    roster, out = small
    sub = tmp_path / "sub"
    sub.mkdir()
    shutil.copy(out / "keys" / "t01.xlsx", sub / "t01.xlsx")
    shutil.copy(out / "t02.xlsx", sub / "t02.xlsx")              # the blank template
    (sub / "t03.xlsx").write_text("not a workbook")
    patch_zip(out / "keys" / "t03.xlsx", sub / "t03 <b onclick=x>final.xlsx",
              strings={"Answer key": "&lt;i&gt;Eve&lt;/i&gt;"})
    rfile = tmp_path / "teams.csv"
    rfile.write_text(roster_text(3))
    sfile = tmp_path / "secret"
    sfile.write_bytes(SECRET)
    fb = tmp_path / "fb"
    res = CliRunner().invoke(cli, ["grade", str(sub), "-o", str(tmp_path / "grades.csv"),
                                   "--roster", str(rfile), "--secret-file", str(sfile),
                                   "--feedback", str(fb), "-j", "2"])
    assert res.exit_code == 0, res.output
    files = sorted(x.name for x in fb.iterdir())
    assert files == sorted([f"{n}.{e}" for n in ("t01.xlsx", "t02.xlsx", "t03.xlsx",
                                                 "t03 <b onclick=x>final.xlsx")
                            for e in ("html", "txt")] + ["summary.html", "summary.txt"])
    for f in fb.glob("*.html"):
        parse_page(f.read_text(encoding="utf-8"))
    summary = "".join(parse_page((fb / "summary.html").read_text()).text)
    assert "Score distribution" in summary and "Pass rate of each check" in summary
    # t01 flew rocket W1: Table 1 gives its apogee as 96 m (launch 25)
    import re
    txt = (fb / "summary.txt").read_text()
    assert re.search(r"t01\.xlsx t01: [\d.]+ / [\d.]+ / 96\n", txt), txt
    assert (tmp_path / "similar.csv").exists()
    for page, words, colour in (
            ("t01.xlsx.html", ["Feedback: t01.xlsx", "Altitude against time",
                               "Speed against time", "reference"], (0xd9, 0x48, 0x0f)),
            ("summary.html", ["Class summary", "Score distribution"], (0x4a, 0x7e, 0xbb))):
        pdf = tmp_path / (page + ".pdf")
        subprocess.run([chromium, "--headless", "--no-sandbox", "--disable-gpu",
                        f"--print-to-pdf={pdf}", "--no-pdf-header-footer",
                        (fb / page).as_uri()], capture_output=True, timeout=120)
        text = subprocess.run(["pdftotext", str(pdf), "-"], capture_output=True, text=True,
                              timeout=60).stdout
        for w in words:
            assert w in text, (page, w)
        # the chart is drawn: pixels of its line (your sheet) or bar colour on the pages
        subprocess.run(["pdftoppm", "-r", "40", str(pdf), str(tmp_path / page)],
                       capture_output=True, timeout=60)
        assert _count_colour(sorted(tmp_path.glob(page + "*.ppm")), colour) > 50, page


def _count_colour(ppms, rgb, tol=40) -> int:
    """Pixels near ``rgb`` in binary PPM (P6) images."""
    n = 0
    for f in ppms:
        data = f.read_bytes()
        parts = data.split(maxsplit=4)
        assert parts[0] == b"P6"
        w, h = int(parts[1]), int(parts[2])
        px = parts[4][:w * h * 3] if parts[3] == b"255" else b""
        for i in range(0, len(px), 3):
            if all(abs(px[i + k] - rgb[k]) <= tol for k in range(3)):
                n += 1
    return n


# -- LMS --------------------------------------------------------------------------------------

def _fake_report(file, score, passed=False):
    """A validate --json report: Numerical (weight 50) all wrong, Simplified (15) all right."""
    return {"file": file, "score": score, "passed": passed, "checks": [
        {"name": "Numerical: Apogee", "category": "numerical", "part": "numerical",
         "passed": passed, "found": 100.0, "expected": 106.5,
         "message": "Apogee is 100; expected 106.5 m."},
        {"name": "Simplified: Eq 3 Thrust (T)", "category": "simplified", "part": "simplified",
         "passed": True}],
        "parts": {"numerical": {"title": "Numerical", "weight": 50.0,
                                "fraction": 1.0 if passed else 0.0},
                  "simplified": {"title": "Simplified", "weight": 15.0, "fraction": 1.0}}}


def test_gradescope_results_have_the_documented_fields():
    d = _fake_report("rocket.xlsx", 33.3)
    r = gradescope.gradescope_results(d)
    assert set(r) >= {"score", "output", "tests"} and isinstance(r["score"], float)
    for t in r["tests"]:
        assert set(t) >= {"name", "score", "max_score", "status", "output", "visibility"}
        assert t["status"] in ("passed", "failed") and t["visibility"] == "visible"
        assert isinstance(t["score"], float) and isinstance(t["max_score"], float)
    # part weights 50 and 15 of the graded 65: worth 76.92 and 23.08 of 100
    by = {t["name"]: t for t in r["tests"]}
    assert by["Numerical"]["max_score"] == 76.92 and by["Numerical"]["score"] == 0
    assert by["Simplified"]["score"] == by["Simplified"]["max_score"] == 23.08
    assert "expected 106.5" in by["Numerical"]["output"]
    hidden = gradescope.gradescope_results(d, no_expected=True)
    assert "106.5" not in json.dumps(hidden)


def test_gradescope_mode_reads_the_submission_folder(small, tmp_path):
    roster, out = small
    sub = tmp_path / "submission"
    sub.mkdir()
    shutil.copy(out / "keys" / "t02.xlsx", sub / "rocket.xlsx")
    results = tmp_path / "results" / "results.json"
    gradescope.run_gradescope(sub, results)
    r = json.loads(results.read_text())
    assert r["score"] == 100.0 and all(t["status"] == "passed" for t in r["tests"])
    empty = tmp_path / "empty"
    empty.mkdir()
    gradescope.run_gradescope(empty, results)
    r = json.loads(results.read_text())
    assert r["score"] == 0 and r["tests"][0]["status"] == "failed"


def test_canvas_names_newest_counts_and_gradebook_columns(tmp_path):
    import os
    files = []
    for name, mtime in (("smithjane_1001_5001_rocket.xlsx", 1), ("smithjane_LATE_1001_5009_rocket-1.xlsx", 2),
                        ("doejohn_1002_5003_rocket.xlsx", 1), ("readme.txt", 1)):
        f = tmp_path / name
        f.write_text("x")
        os.utime(f, (mtime, mtime))
        files.append(f)
    chosen, notes, unknown = lms.pick_newest("canvas", files)
    assert chosen["1001"].name == "smithjane_LATE_1001_5009_rocket-1.xlsx"
    assert notes == ["smithjane_1001_5001_rocket.xlsx: superseded by "
                     "smithjane_LATE_1001_5009_rocket-1.xlsx (student 1001)"]
    assert [f.name for f in unknown] == ["readme.txt"]
    by_file = {str(chosen["1001"]): {"score": 80.0}, str(chosen["1002"]): {"score": 55.5}}
    text = lms.canvas_csv(chosen, by_file, "Rocket apogee (12345)", points=10)
    rows = list(csv.DictReader(io.StringIO(text)))
    # Canvas's import: Student, ID, SIS User ID, SIS Login ID, Section, then assignments
    assert list(rows[0]) == ["Student", "ID", "SIS User ID", "SIS Login ID", "Section",
                             "Rocket apogee (12345)"]
    assert [(r["ID"], r["Rocket apogee (12345)"]) for r in rows] == [("1001", "8.00"),
                                                                      ("1002", "5.55")]


def test_moodle_names_and_grading_worksheet(tmp_path):
    f = tmp_path / "=cmd Jane_4567_assignsubmission_file_rocket.xlsx"
    f.write_text("x")
    s = lms.parse_name("moodle", str(f))
    assert s.student_id == "4567" and s.name == "=cmd Jane"
    text = lms.moodle_csv({"4567": f}, {str(f): {"score": 90.0}}, points=20)
    rows = list(csv.DictReader(io.StringIO(text)))
    # the columns of Moodle's own grading worksheet download (mod/assign gradingtable)
    assert list(rows[0]) == ["Identifier", "Full name", "Email address", "Status", "Grade",
                             "Maximum Grade", "Grade can be changed",
                             "Last modified (submission)", "Last modified (grade)",
                             "Feedback comments"]
    assert [rows[0][k] for k in ("Identifier", "Full name", "Grade", "Maximum Grade")] == \
        ["Participant 4567", "'=cmd Jane", "18.00", "20.00"]


def test_moodle_folders_and_newest_of_several(tmp_path):
    import os
    d = tmp_path / "Jane Smith_4567_assignsubmission_file_"
    d.mkdir()
    old, new = d / "rocket.xlsx", d / "rocket v2.xlsx"
    for f, t in ((old, 1), (new, 2)):
        f.write_text("x")
        os.utime(f, (t, t))
    chosen, notes, unknown = lms.pick_newest("moodle", [old, new])
    assert chosen == {"4567": new} and not unknown
    assert notes == ["rocket.xlsx: superseded by rocket v2.xlsx (student 4567)"]


def test_csv_cells_are_neutralised():
    for bad in ("=1+1", "+1", "-1", "@SUM(A1)", "\t=1", "  =1", "\r=1"):
        assert similarity.csv_cell(bad).startswith("'"), bad
    assert similarity.csv_cell("Jane") == "Jane"


# -- copies -----------------------------------------------------------------------------------

def test_identical_files_metadata_and_tokens_are_evidence_and_generic_values_are_not():
    """Byte-identical files, one person's save (name and time), one Excel document id and one
    team's token in two files are evidence; a generic account name, a value shared by many
    files and one team's own two files are not. (Planted copies of formulas: test_similarity.)"""
    def entry(name, sha, team, token_team, **meta):
        return {"file": name, "sha256": sha, "report": {"course": {
            "metadata": meta, "roster": {"team": team, "token_team": token_team}}}}
    entries = [entry("a.xlsx", "1" * 64, "t1", "t1"),
               entry("b.xlsx", "1" * 64, "t2", "t2"),                  # a's bytes
               entry("c.xlsx", "3" * 64, "t3", "t3", last_modified_by="Jo Park",
                     modified="2026-11-03T10:03:00Z"),
               entry("d.xlsx", "4" * 64, "t4", "t4", last_modified_by="Jo Park",
                     modified="2026-11-03T10:03:00Z"),                 # c's save
               entry("e.xlsx", "5" * 64, "t5", "t6", document_id="{E1}"),
               entry("f.xlsx", "6" * 64, "t6", "t6", document_id="{E1}"),  # e: t6's token
               entry("g.xlsx", "7" * 64, "t7", "t7", last_modified_by="Microsoft Office User"),
               entry("h.xlsx", "8" * 64, "t8", "t8", last_modified_by="Microsoft Office User"),
               entry("i.xlsx", "9" * 64, "t9", "t9", last_modified_by="lab"),
               entry("j.xlsx", "a" * 64, "t10", "t10", last_modified_by="lab"),
               entry("k.xlsx", "b" * 64, "t11", "t11", last_modified_by="lab"),
               entry("l.xlsx", "c" * 64, "t12", "t12", last_modified_by="lab"),   # 4: an account
               entry("m.xlsx", "d" * 64, "t13", "t13", last_modified_by="Al Roy"),
               entry("m2.xlsx", "e" * 64, "t13", "t13", last_modified_by="Al Roy")]  # one team
    found = {(p.a, p.b): set(p.kinds) for p in similarity.find_pairs(entries)}
    assert found == {("a.xlsx", "b.xlsx"): {"identical file"},
                     ("c.xlsx", "d.xlsx"): {"same last saved by", "same save time"},
                     ("e.xlsx", "f.xlsx"): {"same document id", "same token"}}, found


# -- the CLI ----------------------------------------------------------------------------------

@pytest.mark.slow
def test_cli_build_validate_and_grade_for_lms(small, tmp_path, monkeypatch):
    from click.testing import CliRunner

    from rocketsheet.cli import cli
    roster, out = small
    run = CliRunner().invoke
    rfile = tmp_path / "teams.csv"
    rfile.write_text(roster_text(3))
    monkeypatch.delenv("ROCKETSHEET_SECRET", raising=False)
    r = run(cli, ["build", "--roster", str(rfile), "--outdir", str(tmp_path / "o")])
    assert r.exit_code == 2 and "a course secret is needed" in r.output
    monkeypatch.setenv("ROCKETSHEET_SECRET", SECRET.decode())
    r = run(cli, ["build", "--roster", str(rfile), "--outdir", str(tmp_path / "o")])
    assert r.exit_code == 0 and "wrote 3 team template(s)" in r.output
    r = run(cli, ["build", "--roster", str(rfile), "--outdir", str(tmp_path / "o")])
    assert r.exit_code == 2 and "exists; use --force" in r.output
    key = out / "keys" / "t01.xlsx"
    r = run(cli, ["validate", str(key), "--roster", str(rfile)])
    assert r.exit_code == 0, r.output
    r = run(cli, ["validate", str(key), "--roster", str(rfile), "--team", "t02", "--json"])
    assert r.exit_code == 1
    d = json.loads(r.output)
    assert d["course"]["roster"]["token"] == "other team"
    r = run(cli, ["validate", str(key), "--roster", str(rfile), "--team", "nope"])
    assert r.exit_code == 2 and "no such team" in r.output
    gs = tmp_path / "gs"
    gs.mkdir()
    shutil.copy(key, gs / "whatever.xlsx")
    r = run(cli, ["grade", "--gradescope", "--submission-dir", str(gs), "--results",
                  str(tmp_path / "results.json"), "--roster", str(rfile)])
    assert r.exit_code == 0 and json.loads((tmp_path / "results.json").read_text())["score"] \
        == 100.0, r.output    # the token names team t01, whatever the file is called
    sub = tmp_path / "canvas"
    sub.mkdir()
    shutil.copy(out / "keys" / "t01.xlsx", sub / "smithjane_1001_5001_t01.xlsx")
    shutil.copy(out / "t01.xlsx", sub / "smithjane_1001_5000_t01.xlsx")      # the older one
    shutil.copy(out / "t02.xlsx", sub / "doejohn_LATE_1002_5003_t02.xlsx")
    r = run(cli, ["grade", str(sub), "-o", str(tmp_path / "g.csv"), "--lms", "canvas",
                  "--roster", str(rfile), "-j", "2"])
    assert r.exit_code == 0, r.output
    rows = list(csv.DictReader(open(tmp_path / "canvas-grades.csv", encoding="utf-8")))
    assert [(x["ID"], x["Rocket apogee"]) for x in rows][0] == ("1001", "100.00")
    assert "smithjane_1001_5000_t01.xlsx: superseded by smithjane_1001_5001_t01.xlsx" in r.output


def test_newest_file_of_a_team_counts_in_the_summary(tmp_path):
    import os

    from rocketsheet.grading.course import newest_per_team
    files = [tmp_path / "t01.xlsx", tmp_path / "t01 v2.xlsx", tmp_path / "t02.xlsx"]
    for t, f in enumerate(files):
        f.write_text("x")
        os.utime(f, (t, t))
    reports = [{"course": {"roster": {"team": t, "team_from": "file name"}}}
               for t in ("t01", "t01", "t02")]
    counted, notes = newest_per_team(files, reports)
    assert counted == [1, 2]
    assert notes == ["t01.xlsx: superseded by t01 v2.xlsx (team t01)"]


def test_grade_never_replaces_a_foreign_similar_csv(small, tmp_path):
    from click.testing import CliRunner

    from rocketsheet.cli import cli
    _, out = small
    (tmp_path / "similar.csv").write_text("my,own,notes\n")
    r = CliRunner().invoke(cli, ["grade", str(out / "t01.xlsx"), "-o",
                                 str(tmp_path / "grades.csv")])
    assert r.exit_code == 2 and "is not a similar.csv written by rocketsheet" in r.output
    assert (tmp_path / "similar.csv").read_text() == "my,own,notes\n"
    assert not (tmp_path / "grades.csv").exists()


@pytest.mark.parametrize("d", [{}, {"file": "x.xlsx", "checks": [{"passed": False}]},
                               {"file": "y.xlsx", "passed": True, "score": 100, "checks": [
                                   {"name": "N: a", "passed": True, "part": "Numerical",
                                    "diagnosis": "fine"}], "warnings": ["w"]},
                               feedback.error_report("z.xlsx", "z.xlsx is an empty file")])
def test_feedback_renders_any_report_shape(d):
    parse_page(feedback.feedback_html(d))
    assert feedback.feedback_text(d).startswith(page.MARKER)
    parse_page(summary.summary_html([d]))
    gradescope.gradescope_results(d)
