"""The validator over the hand-style corpus (tests/helpers/handstyle/generate.py).

Correct workbooks must pass (exit 0) with no mistake named; wrong ones must fail (exit 1) with
the mistake named in words; debatable ones must get a clean verdict. One test per file, each
writing and validating its own file.
"""

from __future__ import annotations

import pytest

import generate
from cli_agrees import assert_cli_agrees
from conftest import on_demand_cases
from corpus import validate_case
from verdicts import check

pytestmark = pytest.mark.spread       # one file per test: any worker takes the next
CASES = {c.id: c for c in generate.cases()}

#: The files the default run validates: every verdict, every mistake, every set of parts and
#: every layout option's value of the corpus is in one of them at least (``labels``;
#: test_the_default_files_cover_every_label holds it). The seven left to ROCKETSHEET_FULL=1
#: are each a combination of labels these files hold one by one: c01_paper_like (the
#: generator's defaults), c02_sheet1_sheet2, c18_shared_formulas, c20_libreoffice,
#: c33_complete, c35_complete_lo and w18_drag_sign_complete (w02's mistake in c34's sheets).
DEFAULT = (
    "c03_numerical_analytical", "c04_one_sheet", "c05_spanish", "c06_symbols",
    "c07_grams_conversion", "c08_diameter_cm", "c09_ms_time", "c10_ms_ndt", "c11_g_negative",
    "c12_positive_drag", "c13_mach_ke", "c14_blank_row0", "c15_inputs_across",
    "c16_values_below", "c17_defined_names", "c19_shared_spanish_ndt", "c21_libreoffice_own",
    "c22_apogee_ft_first", "c23_dt_002", "c24_dt_01", "c25_dt_001_ndt", "c26_thrust_cell",
    "c27_k_cell", "c28_typed_area", "c29_simp_shares_inputs", "c30_other_rocket",
    "c31_summary_top", "c32_results_right", "c34_complete_es", "c36_fm_fieldlog",
    "d01_thrust_before", "d02_euler_height", "d03_mph_225",
    "w01_feet_as_m", "w02_drag_sign", "w03_grams_as_kg", "w04_no_drag",
    "w05_diameter_as_radius", "w06_mass_not_reduced", "w07_fig22_eq1", "w08_hardcoded",
    "w09_broken_formula", "w10_time_typed_step", "w11_g_sign_twice", "w12_diameter_cm",
    "w13_table_short", "w14_mph_as_ms", "w15_hardcoded_simplified", "w16_feet_column",
    "w17_grams_formula",
)


def labels(case) -> set:
    """What a file stands for in the corpus: its verdict, mistake, parts and each layout
    option with its value (the generator's ``mistake`` option is the mistake itself)."""
    return {("verdict", case.verdict), ("mistake", case.mistake), ("parts", case.parts)} | \
        {("option", k, repr(v)) for k, v in case.options.items() if k != "mistake"}


def test_the_default_files_cover_every_label():
    assert set(DEFAULT) <= set(CASES)
    every = set().union(*map(labels, CASES.values()))
    kept = set().union(*(labels(CASES[c]) for c in DEFAULT))
    assert every - kept == set()


@pytest.mark.slow
@pytest.mark.parametrize("case_id", on_demand_cases(list(CASES), DEFAULT))
def test_handstyle_file(case_id, tmp_path):
    check(*validate_case(CASES[case_id], tmp_path))


@pytest.mark.slow
def test_cli_agrees_with_in_process(tmp_path):
    """The console script gives the exit code and report the in-process run gives."""
    assert_cli_agrees(list(CASES.values()), tmp_path)
