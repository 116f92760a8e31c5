"""The hand-style corpus: team workbooks laid out the way first-year teams lay them out.

    python tests/helpers/handstyle/generate.py OUTDIR

writes one .xlsx per case and ``manifest.json`` (the metadata format is in README.md here).
Each case is a dict of layout choices over ``teams.DEFAULT``; ``teams.build`` writes it. None of
this reads rocketsheet: the formulas are the paper's methods as a team would type them.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

import teams  # noqa: E402
from teams import DEBATABLE, MISTAKES, Case  # noqa: E402

SIMP_NUM = ("simplified", "numerical")
ALL_SIX = ("simplified", "numerical", "fieldlog", "fm", "web", "comparison")
FULL = dict(extra_sheets=("fieldlog", "fm", "web", "comparison"))

# (id, layout in one line, parts, options)
CORRECT = [
    ("c01_paper_like", "Figure 22 and 23 copied: sheets Simplified / Numerical, paper labels",
     SIMP_NUM, {}),
    ("c02_sheet1_sheet2", "Sheet1 = simplified, Sheet2 = numerical, own labels, no feet column",
     SIMP_NUM, dict(simp_sheet="Sheet1", num_sheet="Sheet2", lang="own",
                    cols=("t", "T", "D", "F", "a", "V", "H"), mass_form="direct", mo=0.246,
                    s_eq_col=False)),
    ("c03_numerical_analytical", "sheet 'Numerical Analytical' first, table at row 40, n*dt time",
     SIMP_NUM, dict(num_sheet="Numerical Analytical", simp_sheet="Simple Analytical",
                    simp_first=False, tb_row=40, tb_col=1, time_mode="ndt", sum_row=30, sum_col=1,
                    in_col=1, in_row=2, lang="own2")),
    ("c04_one_sheet", "both methods on one sheet 'Sheet1': simplified A1:D36, numerical from F1",
     SIMP_NUM, dict(simp_sheet="Sheet1", num_sheet="Sheet1", in_col=6, in_row=1, tb_row=22,
                    tb_col=10, sum_col=20, sum_row=2)),
    ("c05_spanish", "Spanish: 'Hoja1' / 'Método numérico', accents, pies column",
     SIMP_NUM, dict(lang="es", simp_sheet="Hoja1", num_sheet="Método numérico")),
    ("c06_symbols", "symbols only (m0, Cd, ρ, Δt, A in m²), units in a row under the header",
     SIMP_NUM, dict(lang="sym", units_row=True, in_units="label", mass_form="direct", mo=0.246,
                    num_sheet="Calc", simp_sheet="Simple")),
    ("c07_grams_conversion", "'Propellant (g)' = 21 with 'Propellant (kg)' = B/1000 beside",
     SIMP_NUM, dict(mp_unit="g", in_units="label", lang="own", s_mp_unit="g")),
    ("c08_diameter_cm", "diameter typed 5.1 in a (cm) cell, a metre conversion cell below",
     SIMP_NUM, dict(area_form="D_cm", lang="own2", in_units="label")),
    ("c09_ms_time", "time column in milliseconds (prev + 50), dt in ms with a seconds cell",
     SIMP_NUM, dict(dt_unit="ms", time_mode="ms_prev", lang="own",
                    sum_items=("apogee", "vmax", "amax", "t_apo"))),
    ("c10_ms_ndt", "time in ms as n*Δt(ms), burn test t/1000 <= Bt, Spanish",
     SIMP_NUM, dict(dt_unit="ms", time_mode="ms_ndt", cond_form="div", lang="es",
                    simp_sheet="Método 1", num_sheet="Método 2")),
    ("c11_g_negative", "g typed as -9.81, weight = m*g added (consistent)",
     SIMP_NUM, dict(g=-9.81, g_negative=True, lang="own", cols=("t", "m", "W", "T", "D", "F",
                                                                    "a", "V", "H"))),
    ("c12_positive_drag", "drag column as a positive magnitude, subtracted in the net force",
     SIMP_NUM, dict(drag_mode="pos", lang="own2")),
    ("c13_mach_ke", "extra Mach and kinetic energy columns, mass column from thrust > 0",
     SIMP_NUM, dict(cols=("t", "T", "m", "D", "F", "a", "V", "H", "Hft", "mach", "ke"),
                    mass_test="T", lang="own")),
    ("c14_blank_row0", "row 0 force cells left blank, table at row 40 column B",
     SIMP_NUM, dict(row0="blank", tb_row=40, tb_col=2, sum_row=30, sum_col=2)),
    ("c15_inputs_across", "inputs across one row (labels row 1, values row 2, units row 3)",
     SIMP_NUM, dict(in_orient="across", tb_row=8, tb_col=1, sum_row=5, sum_col=12,
                    sum_orient="across", mass_form="direct", mo=0.246, lang="own")),
    ("c16_values_below", "each input value below its label, table to the right",
     SIMP_NUM, dict(in_orient="stacked", tb_row=4, tb_col=5, sum_row=1, sum_col=5,
                    sum_orient="across", lang="own2", mass_form="direct", mo=0.246)),
    ("c17_defined_names", "the team's own defined names (dt, Cd, rho, Area, Impulse, BurnTime)",
     SIMP_NUM, dict(names=dict(dt="dt", Cd="Cd", rho="rho", A="Area", I="Impulse", Bt="BurnTime",
                               mo="LaunchMass", mb="EmptyMass", g="grav"))),
    ("c18_shared_formulas", "formulas filled down as Excel writes them (shared formulas)",
     SIMP_NUM, dict(shared=True, lang="own")),
    ("c19_shared_spanish_ndt", "shared formulas, Spanish, n column and n*Δt time",
     SIMP_NUM, dict(shared=True, lang="es", time_mode="ndt", num_sheet="Numérico",
                    simp_sheet="Simplificado")),
    ("c20_libreoffice", "re-saved by LibreOffice (paper layout)",
     SIMP_NUM, dict(lo_resave=True)),
    ("c21_libreoffice_own", "re-saved by LibreOffice, own labels, weight cells W0/Wb",
     SIMP_NUM, dict(lo_resave=True, lang="own", weight_cells=True)),
    ("c22_apogee_ft_first", "'Apogee (ft)' summary row above 'Apogee (m)'",
     SIMP_NUM, dict(sum_items=("apogee_ft", "apogee", "vmax", "amax"), lang="own")),
    ("c23_dt_002", "own inputs: dt 0.02 s, lift-off mass 0.240 kg typed, Cd 0.88",
     SIMP_NUM, dict(dt=0.02, mass_form="direct", mo=0.240, Cd=0.88, lang="own")),
    ("c24_dt_01", "own inputs: dt 0.1 s, burn time 2.16 s (field value)",
     SIMP_NUM, dict(dt=0.1, Bt=2.16, lang="own2")),
    ("c25_dt_001_ndt", "dt 0.01 s as n*dt, impulse 16.84 N·s (NAR)",
     SIMP_NUM, dict(dt=0.01, time_mode="ndt", I=16.84, lang="own")),
    ("c26_thrust_cell", "thrust cell = I/Bt used by the table, IF(t>Bt,0,T) form",
     SIMP_NUM, dict(thrust_cell=True, cond_form="gt", lang="own")),
    ("c27_k_cell", "drag constant k = 0.5*rho*Cd*A in its own cell, radius given",
     SIMP_NUM, dict(k_cell=True, area_form="r", lang="own2")),
    ("c28_typed_area", "area typed 0.0020428 m² (no diameter), inputs in their own order",
     SIMP_NUM, dict(area_form="A", in_order=["I", "Bt", "mo", "mp", "mb", "A", "Cd", "rho", "g",
                                             "dt"], mass_form="direct", mo=0.246)),
    ("c29_simp_shares_inputs", "one input block: the simplified method reads the numerical cells",
     SIMP_NUM, dict(simp_share=True, simp_sheet="Sheet1", num_sheet="Sheet1", in_row=1, in_col=8,
                    s_row=1, s_col=1, tb_row=40, tb_col=1, sum_row=30, sum_col=8,
                    simp_mp=0.021)),
    ("c30_other_rocket", "another rocket: D = 4.8 cm, mass 0.251 kg, rho 1.225, g 9.8",
     SIMP_NUM, dict(D=0.048, mass_form="direct", mo=0.251, rho=1.225, g=9.8, lang="own")),
    ("c31_summary_top", "summary above the table at the left, time of apogee, G's",
     SIMP_NUM, dict(tb_row=30, tb_col=1, sum_row=22, sum_col=1, in_col=5, in_row=1,
                    sum_items=("apogee", "t_apo", "vmax", "amax", "gs"), lang="own")),
    ("c32_results_right", "simplified results to the right of its inputs; zero-typed row-0 drag",
     SIMP_NUM, dict(s_eq_col=False, s_results_below=False, lang="own", row0="sameV")),
    ("c33_complete", "complete: all six parts (Field Log rows, FM, Web Numerical, Comparison)",
     ALL_SIX, dict(FULL)),
    ("c34_complete_es", "complete, Spanish sheet names, Field Log transposed as in Table 1",
     ALL_SIX, dict(FULL, lang="es", fm_lang="es", simp_sheet="Método 1",
                   num_sheet="Método 2", fl_sheet="Datos de vuelo", fm_sheet="Método 3",
                   web_sheet="Método 4", cmp_sheet="Comparación", fl_transposed=True)),
    ("c35_complete_lo", "complete, shared formulas, re-saved by LibreOffice",
     ALL_SIX, dict(FULL, shared=True, lo_resave=True, lang="own")),
    ("c36_fm_fieldlog", "Simplified, Numerical, Field Log and Fehskens-Malewicki only",
     ("simplified", "numerical", "fieldlog", "fm"),
     dict(extra_sheets=("fieldlog", "fm"), lang="own2")),
]

WRONG = [
    ("w01_feet_as_m", "feet_as_m", "'Peak height (m)' = MAX of the feet column",
     SIMP_NUM, dict(lang="own", sum_items=("apogee", "vmax", "amax"))),
    ("w02_drag_sign", "drag_sign", "drag +0.5*Cd*rho*A*V^2 added to the net force",
     SIMP_NUM, dict(lang="own2", extra_s=0.5)),
    ("w03_grams_as_kg", "grams_as_kg", "propellant 21 typed in the kg cell",
     SIMP_NUM, dict(lang="own", mass_form="direct", mo=0.246)),
    ("w04_no_drag", "no_drag", "no drag column; inputs for drag present but unused",
     SIMP_NUM, dict(lang="own")),
    ("w05_diameter_as_radius", "diameter_as_radius", "area = PI()*D^2",
     SIMP_NUM, dict(lang="paper")),
    ("w06_mass_not_reduced", "mass_not_reduced", "mass column stays at the launch mass",
     SIMP_NUM, dict(cols=("t", "T", "m", "D", "F", "a", "V", "H"), lang="own")),
    ("w07_fig22_eq1", "fig22_eq1", "Simplified Eq 1 = mo - mp",
     SIMP_NUM, dict(lang="own", simp_sheet="Sheet1", num_sheet="Sheet2")),
    ("w08_hardcoded", "hardcoded", "one speed cell (row 40 of the table) typed as its rounded value",
     SIMP_NUM, dict(lang="own2", mistake_row=40)),
    ("w09_broken_formula", "broken_formula", "H60 = G60*dt instead of H59+G60*dt",
     SIMP_NUM, dict(tb_row=20, tb_col=2, cols=("t", "T", "D", "F", "a", "V", "H"),
                    in_col=13, in_row=1, sum_row=14, sum_col=10, mistake_row=39, lang="own")),
    ("w10_time_typed_step", "time_typed_step", "time = prev + 0.05 typed while the dt cell is 0.1",
     SIMP_NUM, dict(lang="own")),
    ("w11_g_sign_twice", "g_sign_twice", "g typed -9.81 and the weight still subtracted",
     SIMP_NUM, dict(lang="own", cols=("t", "T", "W", "D", "F", "a", "V", "H"), extra_s=0.5)),
    ("w12_diameter_cm", "diameter_cm", "Diameter (m) = 5.1",
     SIMP_NUM, dict(lang="paper")),
    ("w13_table_short", "table_short", "the table stops at t = 3.0 s",
     SIMP_NUM, dict(lang="own")),
    ("w14_mph_as_ms", "mph_as_ms", "'Max velocity (m/s)' = MAX(V)*2.23694",
     SIMP_NUM, dict(lang="own")),
    ("w15_hardcoded_simplified", "hardcoded_simplified", "Simplified Eq 3 typed 10.3",
     SIMP_NUM, dict(lang="paper")),
    ("w16_feet_column", "feet_column", "height column in feet (x3.28084) headed 'Altitude (m)'",
     SIMP_NUM, dict(lang="own", cols=("t", "T", "D", "F", "a", "V", "H"))),
    ("w17_grams_formula", "grams_formula", "'Propellant (g)' = 21 and 'Propellant (kg)' = B6 (no /1000)",
     SIMP_NUM, dict(lang="own", mp_unit="g", in_units="label")),
    ("w18_drag_sign_complete", "drag_sign", "complete workbook; numerical drag with the wrong sign",
     ALL_SIX, dict(FULL, extra_s=0.5, lang="own")),
]

DEBATE = [
    ("d01_thrust_before", "thrust_before", "thrust while t < Bt: the paper's own sheet",
     SIMP_NUM, dict()),
    ("d02_euler_height", "euler_height", "H(n) = H(n-1) + V(n-1)*dt (explicit Euler)",
     SIMP_NUM, dict(lang="own")),
    ("d03_mph_225", "mph_225", "Eq 5 with the paper's 2.25 mph per m/s",
     SIMP_NUM, dict(lang="paper")),
]

# wrong cases whose mistake makes the flight longer: the table runs to this time (s)
_LONG = {"no_drag": 9.0, "grams_as_kg": 9.0, "grams_formula": 9.0, "mass_not_reduced": 8.0}


def cases(correct=CORRECT, wrong=WRONG, debate=DEBATE) -> list[Case]:
    out = []
    for cid, layout, parts, opts in correct:
        out.append(Case(cid, "pass", layout, None, parts, dict(opts)))
    for cid, mistake, layout, parts, opts in wrong:
        o = dict(opts, mistake=mistake)
        out.append(Case(cid, "fail", layout, mistake, parts, o, list(MISTAKES[mistake][1])))
    for cid, variant, layout, parts, opts in debate:
        out.append(Case(cid, "debatable", layout + f" ({DEBATABLE[variant]})", variant, parts,
                        dict(opts, mistake=variant)))
    return out


def write(outdir: Path, case_list: list[Case]) -> list[dict]:
    """Write every case's workbook and the manifest; return the manifest entries."""
    outdir.mkdir(parents=True, exist_ok=True)
    metas = []
    for case in case_list:
        o = dict(case.options, _parts=case.parts)
        if case.mistake in _LONG:
            o.setdefault("extra_s", _LONG[case.mistake] - 5.0)
        facts = teams.build(o, outdir / case.file)
        if case.mistake in ("broken_formula", "hardcoded"):
            case.cell = facts["cell"]
        if case.mistake == "broken_formula":
            case.keywords = case.keywords + [rf"\b{case.cell}\b"]
        case.expected_apogee_m = round(facts["flight"].apogee_m, 6)
        case.expected_simplified_m = round(facts["simplified"].s_m, 6)
        case.cells = facts["cells"]
        metas.append(case.meta())
    (outdir / "manifest.json").write_text(json.dumps(metas, indent=1, ensure_ascii=False))
    return metas


def main(argv: list[str]) -> int:
    out = Path(argv[1]) if len(argv) > 1 else Path("handstyle-corpus")
    metas = write(out, cases())
    print(f"{len(metas)} workbooks in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
