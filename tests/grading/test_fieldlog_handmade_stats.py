"""Field Log statistics written out by hand: the mean as SUM over a COUNT cell, the sample SD
as SQRT(SUMPRODUCT((x - mean)^2 * ISNUMBER(x)) / (n - 1)) over the mean and count cells, as a
team that does not trust AVERAGE and STDEV writes them. Such a formula reads the launches and
the other statistics' cells; the statistic is what it computes over the launches.

The launch data are Table 1 of the paper (templates/fall2015_field_log.csv); the expected
statistics are computed here with plain Python and checked against REFERENCE.md's Table 1
figures (apogee 97.67 m, SD 8.63 m; thrust time 2.153 s).
"""

from __future__ import annotations

import pytest
from openpyxl import Workbook

from table1_log import FIRST, KEYS, column, run, sample_sd, table1, write_launches


def write(path, *, sd_over_population: bool = False, one_count: bool = False,
          variance_for: str = "", deviation_columns: bool = False):
    wb = Workbook()
    ws = wb.active
    ws.title = "Launch data"
    last = write_launches(ws)
    n, mean, sd = last + 2, last + 3, last + 4
    for j in range(len(KEYS)):
        c = "BCDE"[j]
        rng = f"{c}{FIRST}:{c}{last}"
        ws[f"{c}{n}"] = f"=COUNT({rng})"
        count = f"B{n}" if one_count else f"{c}{n}"   # one count cell for every column
        ws[f"{c}{mean}"] = f"=SUM({rng})/{count}"
        denominator = count if sd_over_population else f"({count}-1)"
        ws[f"{c}{sd}"] = (f"=SQRT(SUMPRODUCT(({rng}-{c}{mean})^2*ISNUMBER({rng}))"
                          f"/{denominator})")
        if KEYS[j] == variance_for:        # the square root left out: the variance
            ws[f"{c}{sd}"] = f"=_xlfn.VAR.S({rng})"
        if deviation_columns:              # dev = x - mean and dev^2 beside each launch
            dev, sq = "HIJK"[j], "LMNO"[j]
            for i, row in enumerate(table1()):
                r = FIRST + i
                ws[f"{dev}{r}"] = f"={c}{r}-${c}${mean}"
                ws[f"{sq}{r}"] = f"={dev}{r}^2"
            ws[f"{c}{sd}"] = f"=SQRT(SUM({sq}{FIRST}:{sq}{last})/({c}{n}-1))"
    ws[f"A{n}"], ws[f"A{mean}"], ws[f"A{sd}"] = "n", "mean", "standard deviation"
    wb.save(path)
    return path


@pytest.mark.parametrize("one_count", [False, True], ids=["own-count", "first-column-count"])
def test_sum_over_count_and_sumproduct_sd_are_the_statistics(tmp_path, one_count):
    # one_count: every column's mean and SD divide by the first column's COUNT (the
    # launches are the same 27), so a statistic reads another column's count cell
    apogee, thrust = column("apogee_m"), column("thrust_time_s")
    assert round(sum(apogee) / len(apogee), 2) == 97.67          # REFERENCE.md, Table 1
    assert round(sample_sd(apogee), 2) == 8.63
    rep = run(write(tmp_path / "f.xlsx", one_count=one_count))
    assert rep.passed, [c.message for c in rep.failed]
    found = {c.name: c.found for c in rep.checks}
    assert found["Field Log: Apogee mean"] == pytest.approx(sum(apogee) / len(apogee))
    assert found["Field Log: Apogee sample SD"] == pytest.approx(sample_sd(apogee))
    assert found["Field Log: Thrust Time mean"] == pytest.approx(sum(thrust) / len(thrust))
    assert found["Field Log: Thrust Time sample SD"] == pytest.approx(sample_sd(thrust))


def test_a_hand_written_population_sd_is_still_named(tmp_path):
    rep = run(write(tmp_path / "f.xlsx", sd_over_population=True))
    assert not rep.passed
    text = " ".join(f"{c.message} {c.diagnosis or ''}" for c in rep.failed)
    assert "population" in text


def test_a_variance_for_the_sd_is_named_with_its_missing_square_root(tmp_path):
    rep = run(write(tmp_path / "f.xlsx", variance_for="thrust_time_s"))
    thrust = column("thrust_time_s")
    sd = next(c for c in rep.failed if c.name == "Field Log: Thrust Time sample SD")
    assert sd.found == pytest.approx(sample_sd(thrust) ** 2, rel=1e-12)
    assert sd.expected == pytest.approx(sample_sd(thrust), rel=1e-12)
    assert "variance" in sd.message and "square root" in sd.message
    assert [c.name for c in rep.failed] == ["Field Log: Thrust Time sample SD"]


def test_an_sd_summed_over_a_squared_deviation_column_is_the_sample_sd(tmp_path):
    # SQRT(SUM(dev^2)/(n-1)): the SD reads the helper column and the count cell, not the
    # launches; the launches are behind the helpers, one per row
    rep = run(write(tmp_path / "f.xlsx", deviation_columns=True))
    assert rep.passed, [c.message for c in rep.failed]
    found = {c.name: c.found for c in rep.checks}
    assert found["Field Log: Apogee sample SD"] == pytest.approx(sample_sd(column("apogee_m")))
    assert found["Field Log: Thrust Time sample SD"] == pytest.approx(
        sample_sd(column("thrust_time_s")))
