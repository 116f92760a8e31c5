"""`rocketsheet grade`: a class in one command."""

from __future__ import annotations

import csv

import pytest

from conftest import run_cli
from handmade import team_workbook

MIX = [dict(), dict(mistakes=["feet"]), dict(cutoff="<"), dict(mistakes=["drag_sign"]),
       dict(time_style="n_dt"), dict(mistakes=["no_mass_drop"])]


def make_class(folder, n=12):
    folder.mkdir(exist_ok=True)
    paths = []
    for i in range(n):
        kw = MIX[i % len(MIX)]
        paths.append(team_workbook(folder / f"team{i:02d}.xlsx", programmer=f"Team {i}", **kw))
    return paths


@pytest.mark.slow
def test_class_into_csv(tmp_path):
    """A class of 12 (each of the six workbook kinds twice), two workers: one row per file in
    file order, each verdict and programmer right."""
    make_class(tmp_path / "subs")
    out = tmp_path / "grades.csv"
    w = tmp_path / "numerical.toml"          # the hand-made workbooks: the numerical part
    w.write_text("[parts]\nnumerical = true\n")
    r = run_cli("grade", str(tmp_path / "subs"), "-o", str(out), "--jobs", "2",
                "--weights", str(w), cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 12
    assert [row["file"].rsplit("/", 1)[1] for row in rows] == [f"team{i:02d}.xlsx"
                                                              for i in range(12)]
    for i, row in enumerate(rows):
        assert row["programmer"] == f"Team {i}"
        want = "pass" if i % len(MIX) in (0, 2, 4) else "fail"
        assert row["verdict"] == want, (i, row)
        # expected on the scheme each sheet is judged on (REFERENCE.md: t <= Bt 114.283 m,
        # the 'before' cut-off t < Bt 109.582 m)
        before = MIX[i % len(MIX)].get("cutoff") == "<"
        assert round(float(row["apogee_expected_m"]), 3) == (109.582 if before else 114.283)
    assert rows[1]["failed_checks"] and "Apogee" in rows[1]["failed_checks"]
    assert round(float(rows[2]["apogee_found_m"]), 3) == 109.582        # 'before' cut-off
    assert float(rows[0]["score"]) == 100 and float(rows[3]["score"]) < 50
    assert "graded 12 file(s)" in r.stdout and "6 pass, 6 fail" in r.stdout


@pytest.mark.slow
def test_weights_from_toml(tmp_path):
    make_class(tmp_path / "subs", n=2)
    w = tmp_path / "w.toml"
    w.write_text("[parts]\nnumerical = true\n")
    out = tmp_path / "g.csv"
    r = run_cli("grade", str(tmp_path / "subs"), "-o", str(out), "--weights", str(w))
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(out.open()))
    assert float(rows[0]["score"]) == 100 and rows[0]["verdict"] == "pass"
    w.write_text("[parts]\nnumerical = true\nsimplified = true\n")
    r = run_cli("grade", str(tmp_path / "subs"), "-o", str(out), "--weights", str(w),
                "--regrade")
    rows = list(csv.DictReader(out.open()))
    # the Simplified part is assigned and missing: failed, never dropped (50 of 65 points)
    assert float(rows[0]["score"]) == 76.9 and rows[0]["verdict"] == "fail"
    w.write_text("[weights]\nbogus = 1\n")
    r = run_cli("grade", str(tmp_path / "subs"), "-o", str(out), "--weights", str(w))
    assert r.returncode == 2 and "unknown category 'bogus'" in r.stderr
