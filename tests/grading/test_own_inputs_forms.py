"""A team's own inputs in forms the finders do not spell, each workbook laid out here by hand:

* a Fehskens-Malewicki sheet in the q/x form (vb = q (1 - e^-x tb)/(1 + e^-x tb), the
  altitudes as logs of force ratios), over the Numerical sheet's inputs, which are the team's
  own (launch mass 0.251 kg, Cd 0.75), so that its results equal no reference run on the
  assignment's or the paper's inputs;
* a Simplified sheet whose coast height is an energy balance (1/2 m V^2 / W) over the team's
  own launch mass, whose impulse and propellant mass move every result the same way;
* a coast time over the thrusting mass instead of the burnout mass, to be named;
* burn and coast rows under t < Bt with the phase written into the rows (the burning rows
  read the thrust cell, the coasting rows hold 0), run again on other inputs.

Every expected number is worked out here: the appendix's closed form (fm_appendix), Figure
22's equations, and the table's own recurrence in a loop.
"""

from __future__ import annotations

import math

import openpyxl
import pytest

from fm_appendix import appendix_apogee
from handmade import numerical_sheet
from rocketsheet.grading import Rubric, validate
from rowtable import fill_down, labelled

OWN = {"rest": 0.240, "payload": 0.011, "cd": 0.75}        # launch mass 0.251 kg
MO = OWN["rest"] + OWN["payload"]
MP, I, BT, D, RHO, G = 0.021, 17.0, 1.65, 0.051, 1.22, 9.81


def _with_numerical(tmp_path, other_title, rows, parts):
    """A workbook of the hand-made Numerical sheet on the team's own inputs, and ``rows``
    (label, value) on a sheet ``other_title`` (``rows`` a function of the Numerical sheet's
    input addresses)."""
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    addr = numerical_sheet(ws, values=OWN)
    labelled(wb.create_sheet(other_title), rows({k: f"Numerical!{v}" for k, v in addr.items()
                                                if isinstance(v, str) and v.startswith("$")}))
    wb.save(tmp_path / "own.xlsx")
    return validate(tmp_path / "own.xlsx", rubric=Rubric(parts=parts))


def test_fm_in_the_q_x_form_over_the_teams_own_inputs(tmp_path):
    def rows(a):
        t = a["bt"]
        return [("k", f"=0.5*{a['rho']}*{a['cd']}*{a['area']}"),
                ("m", f"={a['m0']}-{a['mp']}/2"), ("mb", f"={a['m0']}-{a['mp']}"),
                ("F", f"={a['thrust']}"), ("g", f"={a['g']}"),
                ("q", "=SQRT((B4-B2*B5)/B1)"), ("x", "=2*B1*B6/B2"),
                ("vb", f"=B6*(1-EXP(-B7*{t}))/(1+EXP(-B7*{t}))"),
                ("yb", "=-B2/(2*B1)*LN((B4-B2*B5-B1*B8^2)/(B4-B2*B5))"),
                ("yc", "=B3/(2*B1)*LN((B3*B5+B1*B8^2)/(B3*B5))"),
                ("tc", "=ATAN(B8/SQRT(B3*B5/B1))/SQRT(B1*B5/B3)"),
                ("apogee", "=B9+B10")]
    rep = _with_numerical(tmp_path, "FM", rows, ("numerical", "fm"))
    assert rep.passed, [c.message for c in rep.failed]
    want = appendix_apogee(MO, MP, I, BT, D, RHO, OWN["cd"], G)
    apogee = next(c for c in rep.checks if c.name == "Fehskens-Malewicki: Apogee = yb + yc")
    assert apogee.cell == "B12" and apogee.found == pytest.approx(want, rel=1e-12)
    assert all(s["passed"] for s in rep.input_sets["fm"]) and len(rep.input_sets["fm"]) >= 3


def test_simplified_energy_balance_over_a_teams_own_launch_mass(tmp_path):
    mp_simplified, d = 0.025, 0.5            # Figure 22's propellant mass and drag factor

    def rows(a):
        return [("Total impulse (N s)", I), ("Thrust duration (s)", BT),
                ("Propellant mass (kg)", mp_simplified), ("g (m/s2)", G),
                ("Drag effect factor d", d), ("Lift-off mass mo (kg)", MO),
                ("average mass during burn", "=B6-B3/2"), ("weight at that mass", "=B7*B4"),
                ("average thrust", "=B1/B2"), ("burnout speed", "=(B9/B8-1)*B4*B2"),
                ("height during burn", "=0.5*B10*B2"),
                ("coast height (kinetic energy per unit weight)", "=0.5*B7*B10^2/B8"),
                ("no-air apogee", "=B11+B12"), ("expected apogee S", "=B13*B5")]
    rep = _with_numerical(tmp_path, "Simple Model", rows, ("numerical", "simplified"))
    assert rep.passed, [c.message for c in rep.failed]
    mb = MO - mp_simplified / 2                           # Figure 22, Eq 1 to Eq 10
    vmax = (I / BT / (mb * G) - 1) * G * BT
    s = d * (vmax / 2 * BT + vmax ** 2 / (2 * G))
    found = next(c for c in rep.checks if c.cell == "B14" and c.sheet == "Simple Model")
    assert found.found == pytest.approx(s, rel=1e-12)
    roles = {r["role"]: r["cell"] for r in rep.input_roles["simplified"]}
    # the impulse and the propellant both raise every result: told apart by how much
    assert roles["impulse"] == "Simple Model!B1" and roles["mp"] == "Simple Model!B3"


def test_a_coast_time_over_the_thrusting_mass_is_named(tmp_path):
    def rows(a):
        return [("k", f"=0.5*{a['rho']}*{a['cd']}*{a['area']}"),
                ("m", f"={a['m0']}-{a['mp']}/2"), ("mb", f"={a['m0']}-{a['mp']}"),
                ("F", f"={a['thrust']}"), ("g", f"={a['g']}"),
                ("q", "=SQRT(B1*(B4-B2*B5))"),
                ("vb", f"=SQRT((B4-B2*B5)/B1)*TANH({a['bt']}/B2*B6)"),
                ("yb", f"=B2/B1*LN(COSH({a['bt']}/B2*B6))"),
                ("yc", "=B3/(2*B1)*LN(B1*B7^2/(B3*B5)+1)"),
                ("tc", "=SQRT(B2/(B5*B1))*ATAN(B7*SQRT(B1/(B5*B2)))"),      # m, not mb
                ("apogee", "=B8+B9")]
    rep = _with_numerical(tmp_path, "FM", rows, ("numerical", "fm"))
    tc = next(c for c in rep.failed if c.name == "Fehskens-Malewicki: Coast time tc")
    assert "uses the average thrusting mass m = mo - mp/2 instead of the burnout mass" \
        in tc.message


def _lt_rows_flight(m0, mp, impulse, bt, d, rho, cd, g, dt, rows):
    """Apogee of the table below: its own recurrence, with the burning rows those whose time
    is below the burn time."""
    area, thrust = math.pi * d * d / 4, impulse / bt
    v = h = top = 0.0
    for n in range(rows):
        burning = n * dt < bt - 1e-9
        m = m0 if burning else m0 - mp
        drag = -0.5 * cd * rho * area * v * v if n else 0.0
        a = ((thrust if burning else 0.0) - m * g + drag) / m
        if n:
            v += a * dt
            h += v * dt
        top = max(top, h)
    return top


def test_t_below_bt_with_the_phase_written_into_the_rows(tmp_path):
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    labelled(ws, [("Launch mass", MO), ("Propellant", MP), ("Diameter", D), ("rho", RHO),
                  ("g", G), ("Cd", 0.95), ("dt", 0.05), ("Impulse", I), ("Burn time", BT),
                  ("Burnout mass", "=B1-B2"), ("Area", "=PI()*B3^2/4"), ("Thrust", "=B8/B9")])
    ws["D1"], ws["E1"] = "Apogee (m)", "=MAX(J3:J162)"
    for col, head in zip("CDEFGHIJ", ("t", "T", "m", "Drag", "Fnet", "a", "v", "h")):
        ws[f"{col}2"] = head
    common = {"C": ("=0", "=C{q}+$B$7"), "F": ("=0", "=-0.5*$B$6*$B$4*$B$11*I{q}^2"),
              "G": "=D{r}-E{r}*$B$5+F{r}", "H": "=G{r}/E{r}",
              "I": ("=0", "=I{q}+H{r}*$B$7"), "J": ("=0", "=J{q}+I{r}*$B$7")}
    burn_rows = 33                       # t = 0 to 1.60 s: below the burn time of 1.65 s
    fill_down(ws, 3, burn_rows, {**common, "D": "=$B$12", "E": "=$B$1"})
    coast = {k: (v[1] if isinstance(v, tuple) else v) for k, v in common.items()}
    fill_down(ws, 3 + burn_rows, 160 - burn_rows, {**coast, "D": lambda i: 0, "E": "=$B$10"})
    ws["E1"] = "=MAX(J3:J162)"
    wb.save(tmp_path / "lt.xlsx")
    rep = validate(tmp_path / "lt.xlsx", rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    want = _lt_rows_flight(MO, MP, I, BT, D, RHO, 0.95, G, 0.05, 160)
    apogee = next(c for c in rep.checks if c.cell == "E1")
    assert apogee.found == pytest.approx(want, rel=1e-12)
    assert len(rep.input_sets["numerical"]) >= 3
    assert all(s["passed"] for s in rep.input_sets["numerical"])


@pytest.mark.parametrize("team", ["Team A", "Team B", "Team C"])
def test_a_burn_time_rounded_to_the_nearest_row_follows_other_inputs(tmp_path, team):
    # thrust while t <= Bt + dt/2: the nearest row to the burn time burns; on the paper's
    # 1.65 s (33 steps) that is t <= Bt, and so it must stay on every other input set, whose
    # burn times lie in the first half of a step past 1.65 s (three files, so three seeds)
    wb = openpyxl.Workbook()
    ws = wb.active
    ws.title = "Numerical"
    addr = numerical_sheet(ws, cutoff="<=$B$11/2+")
    ws["K1"] = team
    assert ws["B21"].value == "=IF(A21<=$B$11/2+$B$13,$B$14,0)"     # dt is B11, Bt B13
    wb.save(tmp_path / "round.xlsx")
    rep = validate(tmp_path / "round.xlsx", rubric=Rubric(parts=("numerical",)))
    assert rep.passed, [c.message for c in rep.failed]
    apogee = next(c for c in rep.checks if c.cell == addr["apogee"])
    assert round(apogee.found, 3) == 114.283                   # REFERENCE.md, 1.65 s, t <= Bt
    sets = rep.input_sets["numerical"]
    assert len(sets) >= 3 and all(s["passed"] for s in sets)
    assert all(0 < s["inputs"]["burn_time_s"] / 0.05 - 33 < 0.5 for s in sets)
