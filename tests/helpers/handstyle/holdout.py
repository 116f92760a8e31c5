"""A second, held-out set of team workbooks, with layout choices generate.py does not use.

The grading helper tunes the matcher against generate.py's corpus only; this set measures
whether that generalises. Same metadata format (README.md here).

    python tests/helpers/handstyle/holdout.py OUTDIR
"""

from __future__ import annotations

import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
if str(HERE) not in sys.path:
    sys.path.insert(0, str(HERE))

import generate  # noqa: E402

S_N = ("simplified", "numerical")
ALL_SIX = generate.ALL_SIX

CORRECT = [
    ("h01_pairs_row", "inputs as label,value,unit triples along row 2; table from row 6 col A",
     S_N, dict(in_orient="pairs", in_row=2, tb_row=7, tb_col=1, sum_row=4, sum_col=1,
               sum_orient="across", mass_form="direct", mo=0.246, lang="own2",
               simp_sheet="Rocket 1", num_sheet="Rocket 2")),
    ("h02_inputs_below_table", "table at the top (row 3), inputs in a block to its right at row 30",
     S_N, dict(tb_row=3, tb_col=1, in_row=30, in_col=11, sum_row=3, sum_col=11, lang="own",
               num_sheet="Cálculos", simp_sheet="Resumen")),
    ("h03_ms_gt_negative_g", "time in ms, IF(t>Bt*1000,0,T), g = -9.81 with W0/Wb cells",
     S_N, dict(dt_unit="ms", time_mode="ms_prev", cond_form="gt", g=-9.81, g_negative=True,
               weight_cells=True, lang="sym", in_units="label")),
    ("h04_positive_drag_shared", "drag magnitude subtracted, shared formulas, own names",
     S_N, dict(drag_mode="pos", shared=True,
               names=dict(dt="TimeStep", Cd="DragCoeff", rho="AirDensity", A="FrontalArea",
                          mo="m_launch", mb="m_burnout"), lang="own")),
    ("h05_bt216_dt0025", "burn time 2.16 s, dt 0.025 s as n*dt, mass in grams converted",
     S_N, dict(Bt=2.16, dt=0.025, time_mode="ndt", mp_unit="g", in_units="label",
               lang="es", simp_sheet="Analítico", num_sheet="Numérico")),
    ("h06_one_sheet_stacked", "one sheet 'Project': stacked inputs, table at row 40, Mach column",
     S_N, dict(simp_sheet="Project", num_sheet="Project", s_row=1, s_col=1, in_orient="stacked",
               in_row=1, in_col=6, tb_row=40, tb_col=1, sum_row=2, sum_col=9,
               cols=("t", "T", "D", "F", "m", "a", "V", "H", "mach"), lang="own2")),
    ("h07_complete_paper", "complete with all six parts, paper labels, Field Log transposed",
     ALL_SIX, dict(generate.FULL, fl_transposed=True)),
    ("h08_cd077_k", "Cd 0.77 (no launch-lug allowance), k cell, D in cm",
     S_N, dict(Cd=0.77, k_cell=True, area_form="D_cm", lang="own")),
]

WRONG = [
    ("h21_num_fig22_mass", "num_fig22_mass", "numerical burnout mass = mo - mp/2",
     S_N, dict(lang="own2")),
    ("h22_feet_column_es", "feet_column", "Spanish; altura column in feet headed (m)",
     S_N, dict(lang="es", cols=("t", "T", "D", "F", "a", "V", "H"))),
    ("h23_drag_sign_pos", "drag_sign", "drag magnitude column added instead of subtracted",
     S_N, dict(drag_mode="pos", lang="own", extra_s=0.5)),
    ("h24_grams_simplified", "grams_as_kg_simplified", "Simplified mp typed 25 (kg cell)",
     S_N, dict(lang="own")),
    ("h25_radius_cm", "diameter_as_radius", "diameter in cm converted, then area = PI()*D^2",
     S_N, dict(area_form="D_cm", lang="own2")),
    ("h26_mass_w0", "mass_not_reduced", "W0/Wb weight cells but W0 used after burnout too",
     S_N, dict(weight_cells=True, lang="own")),
    ("h27_broken_ms", "broken_formula", "time in ms; one height cell =V*dt",
     S_N, dict(dt_unit="ms", time_mode="ms_prev", mistake_row=25, lang="own")),
    ("h28_short_dt01", "table_short", "dt 0.1 s and the table stops at 3.0 s",
     S_N, dict(dt=0.1, lang="own2")),
    ("h29_hardcoded_shared", "hardcoded", "shared formulas with one speed cell typed",
     S_N, dict(shared=True, mistake_row=60, lang="es")),
    ("h30_no_drag_complete", "no_drag", "complete workbook; numerical sheet without drag",
     ALL_SIX, dict(generate.FULL, lang="own")),
]


def cases():
    return generate.cases(CORRECT, WRONG, [])


def main(argv: list[str]) -> int:
    out = Path(argv[1]) if len(argv) > 1 else Path("handstyle-holdout")
    metas = generate.write(out, cases())
    print(f"{len(metas)} workbooks in {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
