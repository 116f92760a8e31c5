"""A Field Log on a sheet the team calls "Flights" (the name of a sheet the builder adds for
its own report, known to the grader by its title, not by the name alone), with helper columns
of each launch's deviation and squared deviation, and the sample SD written from them,
SQRT(SUM(dev^2)/(COUNT(x)-1)). The launch data are Table 1 of the paper
(templates/fall2015_field_log.csv); the expected statistics are computed here."""

from __future__ import annotations

import pytest
from openpyxl import Workbook

from table1_log import column, run, sample_sd, table1


def test_an_sd_from_squared_deviation_columns_on_a_sheet_named_flights(tmp_path):
    wb = Workbook()
    ws = wb.active
    ws.title = "Flights"
    ws.append(["Launch", "Apogee (m)", "dev", "dev^2", "Thrust time (s)", "dev", "dev^2"])
    for i, row in enumerate(table1()):
        r = i + 2
        ws.append([i + 1, float(row["apogee_m"]), f"=B{r}-$B$30", f"=C{r}^2",
                   float(row["thrust_time_s"]), f"=E{r}-$E$30", f"=F{r}^2"])
    ws["A30"], ws["B30"], ws["E30"] = "mean", "=AVERAGE(B2:B28)", "=AVERAGE(E2:E28)"
    ws["A31"] = "sample SD"
    ws["B31"] = "=SQRT(SUM(D2:D28)/(COUNT(B2:B28)-1))"
    ws["E31"] = "=SQRT(SUM(G2:G28)/(COUNT(E2:E28)-1))"
    wb.save(tmp_path / "f.xlsx")
    rep = run(tmp_path / "f.xlsx")
    assert rep.passed, [c.message for c in rep.failed]
    apogee, thrust = column("apogee_m"), column("thrust_time_s")
    assert round(sample_sd(apogee), 2) == 8.63                     # REFERENCE.md, Table 1
    found = {c.name: c for c in rep.checks}
    sd = found["Field Log: Apogee sample SD"]
    assert sd.cell == "B31" and sd.found == pytest.approx(sample_sd(apogee), rel=1e-12)
    assert found["Field Log: Thrust Time sample SD"].found == pytest.approx(sample_sd(thrust),
                                                                           rel=1e-12)
