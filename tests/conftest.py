"""Shared test helpers. Expected numbers come from the paper (REFERENCE.md), cited by figure; a
file a test reads is made by the test or shipped in tests/data/ with its source cited."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent
DATA = HERE / "data"
#: The shared helpers (corpus generators, fuzzers, hand-made and hostile workbooks), imported
#: by their module names from any test folder.
HELPERS = HERE / "helpers"
for _folder in (HELPERS, HELPERS / "handstyle"):
    if str(_folder) not in sys.path:
        sys.path.insert(0, str(_folder))

# `grade` records the grade sheets it wrote in the user's state folder (grading/ledger.py):
# the tests' records go to a folder of their own, never the user's.
if "ROCKETSHEET_STATE_DIR" not in os.environ:
    import tempfile
    os.environ["ROCKETSHEET_STATE_DIR"] = tempfile.mkdtemp(prefix="rocketsheet-test-state-")


def soffice_path() -> str | None:
    return shutil.which("soffice") or shutil.which("libreoffice")


@pytest.fixture(scope="session")
def soffice() -> str:
    """LibreOffice, or a skip; a failure when ROCKETSHEET_REQUIRE_LIBREOFFICE=1 (CI)."""
    exe = soffice_path()
    if exe is None:
        if os.environ.get("ROCKETSHEET_REQUIRE_LIBREOFFICE") == "1":
            pytest.fail("LibreOffice (soffice) is required here but is not installed")
        pytest.skip("LibreOffice (soffice) is not installed")
    return exe


def require_tools(tools: tuple[str, ...], package: str) -> None:
    """Skip when a tool is missing; fail instead when ROCKETSHEET_REQUIRE_LIBREOFFICE=1 (CI)."""
    missing = [t for t in tools if shutil.which(t) is None]
    if missing:
        if os.environ.get("ROCKETSHEET_REQUIRE_LIBREOFFICE") == "1":
            pytest.fail(f"{package} ({', '.join(missing)}) is required here but missing")
        pytest.skip(f"{package} ({', '.join(missing)}) is not installed")


@pytest.fixture(scope="session")
def poppler() -> None:
    """poppler-utils (pdftoppm, pdftotext, pdffonts), or a skip (a failure in CI)."""
    require_tools(("pdftoppm", "pdftotext", "pdffonts"), "poppler-utils")


@pytest.fixture(scope="session")
def chromium() -> str:
    """Chromium (headless, to render pages as a reader sees them), or a skip (a failure in
    CI)."""
    require_tools(("chromium",), "chromium")
    return shutil.which("chromium")


@pytest.fixture(scope="session")
def paper_key_file(tmp_path_factory) -> Path:
    """The paper's answer key (dt = 0.05 s), built once per session (per xdist worker). Do not
    change it: take a copy with ``copy_into``."""
    from rocketsheet.sheets.builder import build_workbook, write_workbook
    from rocketsheet.model.presets import paper_scenario
    return write_workbook(build_workbook(paper_scenario()),
                          tmp_path_factory.mktemp("paper-key") / "key.xlsx")


def build_method_key(scenario, **kw):
    """The answer key of ``scenario`` without its two report sheets, Runs and Flights: the five
    graded parts' sheets and Comparison as the builder writes them (Comparison's four links to
    the Runs sheet are #REF!, so not for the comparison part). Those two sheets are three
    quarters of a key's formula cells and of the time validate and openpyxl take over it, and
    no default part reads them: validate reports on such a key what it reports on the whole
    key (tests/test_fixtures.py holds it)."""
    from rocketsheet.sheets import builder
    report = (builder.build_runs_sheet, builder.build_flights_sheet)
    every = list(builder.SHEET_BUILDERS)
    builder.SHEET_BUILDERS[:] = [b for b in every if b not in report]
    try:
        return builder.build_workbook(scenario, **kw)
    finally:
        builder.SHEET_BUILDERS[:] = every


@pytest.fixture(scope="session")
def method_key_file(tmp_path_factory) -> Path:
    """The paper's answer key (dt = 0.05 s) without the report sheets (``build_method_key``),
    built once per session, for tests that change a part and validate it; take a copy with
    ``copy_into``."""
    from rocketsheet.sheets.builder import write_workbook
    from rocketsheet.model.presets import paper_scenario
    return write_workbook(build_method_key(paper_scenario()),
                          tmp_path_factory.mktemp("method-key") / "key.xlsx")


@pytest.fixture(scope="session")
def motor_key_file(tmp_path_factory) -> Path:
    """The paper's answer key flown on the Estes D12 thrust curve (``build --motor
    Estes_D12``), built once per session; take a copy with ``copy_into``."""
    from rocketsheet.model.motors import preset_motor
    from rocketsheet.model.presets import paper_scenario
    from rocketsheet.sheets.builder import build_workbook, write_workbook
    return write_workbook(build_workbook(paper_scenario(), motor=preset_motor("Estes_D12")),
                          tmp_path_factory.mktemp("motor-key") / "key_motor.xlsx")


@pytest.fixture(scope="session")
def paper_template_file(tmp_path_factory) -> Path:
    """The paper's student template, built once per session; take a copy with ``copy_into``."""
    from rocketsheet.sheets.builder import build_workbook, write_workbook
    from rocketsheet.model.presets import paper_scenario
    return write_workbook(build_workbook(paper_scenario(), student=True),
                          tmp_path_factory.mktemp("paper-template") / "student.xlsx")


@pytest.fixture(scope="session")
def roster3_files(tmp_path_factory) -> Path:
    """A course of three teams (tests/helpers/course_files.roster_text(3), the tests'
    SECRET): each team's template and key as ``build --roster --key`` writes them, built once
    per session for test_course and test_course_records (one xdist group, "roster3"). A roster
    file's student_ids column changes none of these bytes. Read them; do not change them."""
    from course_files import SECRET, roster_text
    from rocketsheet.grading.roster import build_roster, parse_roster
    from rocketsheet.model.presets import paper_scenario
    out = tmp_path_factory.mktemp("roster3")
    build_roster(parse_roster(roster_text(3), paper_scenario()), out, SECRET, keys=True)
    return out


@pytest.fixture(scope="session")
def recalculated(soffice, tmp_path_factory, request) -> dict:
    """Every workbook a test module registered with ``lobatch.recalculate``, recalculated by
    LibreOffice in one run (tests/helpers/lobatch.py): name -> [(file, LibreOffice's .xlsx)].
    Do not change the files: take a copy with ``copy_into``."""
    import lobatch
    return lobatch.run(tmp_path_factory.mktemp("recalculated"), request.getfixturevalue)


@pytest.fixture(scope="session")
def paper_key_report(paper_key_file):
    """``grading.validate`` of the paper's key, the default rubric (every part), once per
    session: several tests start from it. Read it; do not change it."""
    from rocketsheet.grading import validate
    return validate(paper_key_file)


@pytest.fixture(scope="session")
def paper_template_report(paper_template_file):
    """``grading.validate`` of the empty student template, the default rubric, once per
    session. Read it; do not change it."""
    from rocketsheet.grading import validate
    return validate(paper_template_file)


def copy_into(src: Path, folder: Path, name: str | None = None) -> Path:
    """A private copy of a shared built file (so a test that changes it changes only its own)."""
    folder.mkdir(parents=True, exist_ok=True)
    return Path(shutil.copy2(src, folder / (name or src.name)))


@pytest.fixture(scope="session", autouse=True)
def _cli_server():
    """run_cli's server (tests/helpers/cliserver.py) stops when the session ends."""
    yield
    import cliserver
    cliserver.close()


def console_script() -> str:
    beside = Path(sys.executable).parent / "rocketsheet"
    exe = str(beside) if beside.exists() else shutil.which("rocketsheet")
    assert exe, "the rocketsheet console script is not on PATH"
    return exe


def run_cli(*args: str, cwd: Path | None = None, timeout: float = 300) -> subprocess.CompletedProcess:
    """Run the console script's command in a process of its own: a child forked by a server
    that has imported rocketsheet.cli once (tests/helpers/cliserver.py; the same exit code,
    stdout and stderr, without ~0.3 s of start-up per call)."""
    import cliserver
    return cliserver.run(console_script(), args, cwd=cwd, timeout=timeout)


def run_console_script(*args: str, cwd: Path | None = None, timeout: float = 300
                       ) -> subprocess.CompletedProcess:
    """Run the installed console script itself in a fresh process."""
    return subprocess.run([console_script(), *args], cwd=cwd, capture_output=True, text=True,
                          timeout=timeout)


def shown(x: float, places: int) -> float:
    """The value a spreadsheet displays with ``places`` decimals: 15 significant digits first,
    then half-up rounding (Excel shows 0.2335 as 0.234; Python's round gives 0.233)."""
    from decimal import ROUND_HALF_UP, Decimal
    d = Decimal(f"{x:.15g}").quantize(Decimal(1).scaleb(-places), rounding=ROUND_HALF_UP)
    return float(d)


def eng_points(path) -> tuple[list, list]:
    """A RASP .eng curve as the tests read it, independently of rocketsheet.model.motors:
    (0, 0), then every 'time thrust' line (comments after ';' dropped)."""
    t, f = [0.0], [0.0]
    for line in Path(path).read_text().splitlines():
        body = line.split(";")[0].split()
        if len(body) == 2:
            t.append(float(body[0]))
            f.append(float(body[1]))
    return t, f


#: Set to 1 to run the tests marked ``on_demand`` as well: every file of each corpus (the
#: default run keeps a subset that covers every mistake and layout kind, listed in the test)
#: and the second cross-check of a kind (the default run keeps the most demanding one).
FULL_RUN = os.environ.get("ROCKETSHEET_FULL") == "1"


def on_demand_cases(cases, default) -> list:
    """``cases`` (ids, or ``pytest.param``s) with those not in ``default`` marked
    ``on_demand``: they run only with ROCKETSHEET_FULL=1."""
    default = set(default)
    out = []
    for case in cases:
        case_id = case.values[0] if hasattr(case, "values") else case
        if case_id in default:
            out.append(case)
        elif hasattr(case, "values"):
            out.append(pytest.param(*case.values, id=case.id,
                                    marks=[*case.marks, pytest.mark.on_demand]))
        else:
            out.append(pytest.param(case, marks=pytest.mark.on_demand))
    return out


@pytest.hookimpl(tryfirst=True)
def pytest_collection_modifyitems(config, items):
    """Scheduling over the two workers (``--dist loadgroup``): a module's tests run on one
    worker, so its module fixtures are built once, unless the module is marked ``spread``
    (independent tests, each doing its own work: they go to whichever worker is free); a test
    that names its own ``xdist_group`` keeps it. Modules holding a slow test are sent first, so
    the long ones do not start last and leave one worker idle (each module keeps its order).
    The tests marked ``on_demand`` are deselected unless ROCKETSHEET_FULL=1."""
    if not FULL_RUN:
        later = [item for item in items if item.get_closest_marker("on_demand")]
        if later:
            config.hook.pytest_deselected(items=later)
            items[:] = [item for item in items if not item.get_closest_marker("on_demand")]
    for item in items:
        if item.get_closest_marker("xdist_group") is None and \
                item.get_closest_marker("spread") is None:
            item.add_marker(pytest.mark.xdist_group(item.module.__name__))
    slow_modules = {item.module.__name__ for item in items if item.get_closest_marker("slow")}
    items.sort(key=lambda item: item.module.__name__ not in slow_modules)


def pytest_report_header(config):
    if not FULL_RUN:
        return ("on-demand tests (marked on_demand: the rest of each corpus, repeated "
                "cross-checks) are deselected; ROCKETSHEET_FULL=1 runs them")
