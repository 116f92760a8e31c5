#!/usr/bin/env python3
"""A snapshot of what rocketsheet makes of a fixed set of workbooks, to hold a refactoring to
"behaviour does not change".

    python tests/tools/snapshot.py OUTDIR [--inputs DIR] [--jobs N]
    diff -r BEFORE AFTER

Builds or generates the workbooks (answer keys at several dt, the student template, the
``--motor`` key, per-team roster builds, the hand-style corpus of tests/helpers/handstyle and its
held-out set, the hostile files of tests/helpers/hostile.py, the batch corpus of
tests/helpers/batchcorpus.py, the student-style sheets of benchmarks/bench_eval.py, the random
and LibreOffice grids of the engine tests, hand-made team sheets with each mistake), then
writes per file, into
``OUTDIR/<group>/<file>/``:

* ``reader.txt``: the reader's output (every sheet's constants, formulas, array formulas and
  cached values, defined names), one line per cell, values as ``repr``;
* ``fast.txt``, ``auto.txt``: every formula cell's value from the fast engine alone and from
  ``auto`` (floats as ``repr``, so to the bit), and what the evaluation reported;
* ``formulas.txt``: the same from formulas.ExcelModel, on the files it evaluates in a few
  seconds: those of at most FORMULAS_MAX_CELLS formula cells (``INDEX.txt`` lists them);
* ``validate.txt``, ``validate.json``: ``rocketsheet validate`` and ``validate --json``, run
  as the console script in the file's folder (stdout, stderr, exit code).

``OUTDIR/commands/`` holds the output of the commands that read no workbook (``solve``,
``flights``, ``presets``, ``inputs``, every ``--help``, and the options they refuse), and of
``calc`` on the keys; ``OUTDIR/grade/`` the grade sheet, feedback pages and copies of two
``grade`` runs (a class folder, and the roster's files against the roster). The inputs are made afresh in every run (fixed seeds); a built file's
bytes vary (openpyxl stamps the time), so what is compared is what is read from them. With
``--inputs DIR`` they are kept there.
"""

from __future__ import annotations

import argparse
import concurrent.futures
import hashlib
import json
import multiprocessing
import os
import re
import shutil
import stat
import sys
import tempfile
import traceback
from pathlib import Path

HERE = Path(__file__).resolve().parent
TESTS = HERE.parent
REPO = TESTS.parent
for p in (TESTS, TESTS / "helpers", TESTS / "helpers" / "handstyle", REPO / "benchmarks"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))

#: formulas.ExcelModel evaluates a workbook of this many formula cells in a few seconds.
FORMULAS_MAX_CELLS = 300
#: validate's own limit is 60 s; a loaded machine must not turn a verdict into a timeout.
TIMEOUT = "600"


# ------------------------------------------------------------------------------------------
# The inputs: {group: [path, ...]}


#: the console script of the Python that runs this script (a venv's bin/rocketsheet)
CONSOLE = Path(sys.executable).parent / "rocketsheet"


def _cli(args: list[str], cwd: Path) -> tuple[int, str, str]:
    """The console script's exit code, stdout and stderr (tests/helpers/cliserver.py runs it)."""
    import cliserver
    p = cliserver.run(str(CONSOLE), args, cwd=cwd, timeout=1800)
    return p.returncode, p.stdout, p.stderr


def _build(folder: Path, name: str, *args: str) -> Path:
    rc, out, err = _cli(["build", *args, "-o", name], folder)
    if rc != 0:
        raise SystemExit(f"build {' '.join(args)} failed: {err}")
    return folder / name


def keys(d: Path) -> list[Path]:
    d.mkdir(parents=True)
    out = [_build(d, f"key_dt{dt}.xlsx", "--dt", dt) for dt in ("0.2", "0.1", "0.05", "0.02")]
    out.append(_build(d, "key_before.xlsx", "--thrust-cutoff", "before"))
    out.append(_build(d, "key_figure26.xlsx", "--preset", "figure26"))
    out.append(_build(d, "key_bt216.xlsx", "--burn-time", "2.16", "--dt", "0.1"))
    out.append(_build(d, "student.xlsx", "--student"))
    out.append(_build(d, "student_dt01.xlsx", "--student", "--dt", "0.1"))
    out.append(_build(d, "motor_key.xlsx", "--motor", "Estes_D12"))
    out.append(_build(d, "motor_student.xlsx", "--motor", "Estes_D12", "--student"))
    return out


def roster(d: Path) -> list[Path]:
    from course_files import SECRET, roster_text
    d.mkdir(parents=True)
    (d / "teams.csv").write_text(roster_text(2))
    (d / "secret.txt").write_bytes(SECRET)
    rc, out, err = _cli(["build", "--roster", "teams.csv", "--secret-file", "secret.txt",
                         "--outdir", "teams", "--key"], d)
    if rc != 0:
        raise SystemExit(f"build --roster failed: {err}")
    return sorted(p for p in (d / "teams").rglob("*.xlsx"))


def handstyle(d: Path, holdout: bool) -> list[Path]:
    """The corpus as tests/helpers/handstyle/generate.py writes it, re-saved by LibreOffice
    where a case asks (as resave.py does for tests/data/handstyle)."""
    import generate
    import holdout as held
    from rocketsheet.xlsx.libreoffice import convert_many
    metas = generate.write(d, held.cases() if holdout else generate.cases())
    lo = [d / m["file"] for m in metas if m["lo_resave"]]
    if lo and (shutil.which("soffice") or shutil.which("libreoffice")):
        src = d / "before-libreoffice"
        src.mkdir()
        moved = [Path(shutil.move(f, src / f.name)) for f in lo]
        for f, saved in zip(moved, convert_many(moved, src / "saved")):
            shutil.move(saved, d / f.name)
        shutil.rmtree(src)
    elif lo:
        print("snapshot: no LibreOffice; the re-saved hand-style files are left out",
              file=sys.stderr)
        for f in lo:
            f.unlink()
    return sorted(d.glob("*.xlsx"))


def hostile(d: Path) -> list[Path]:
    import hostile as h
    d.mkdir(parents=True)
    out = [h.make(name, d) for name in h.ALL]
    out.append(h.xlsm(d))
    copy, target = h.external_reference(d)
    out += [copy, target]
    out += [h.unknown_function(d), h.whole_sheet_range(d)]
    out.append(Path(shutil.move(h.chain(d, 2000), d / "chain2000.xlsx")))
    out += [h.chain(d), h.distinct_formulas(d)]
    return out


def batch(d: Path) -> list[Path]:
    """The regular files of the batch corpus (its links and FIFOs are the batch's business)."""
    from batchcorpus import make_corpus
    make_corpus(d)
    return sorted(p for p in d.rglob("*") if p.is_symlink() is False and
                  stat.S_ISREG(p.lstat().st_mode))


def grids(d: Path) -> list[Path]:
    from excelgrid import excel_grid
    from randomgrid import random_grid, random_grids
    d.mkdir(parents=True)
    out = [random_grid(d / f"random{seed}.xlsx", seed) for seed in range(12)]
    out.append(random_grid(d / "random_large.xlsx", 99, rows=20, cols=6, n_formulas=120))
    out.append(random_grids(d / "random_sheets.xlsx", range(100, 106)))
    out.append(excel_grid(d / "excelgrid.xlsx")[0])
    return out


def student_style(d: Path) -> list[Path]:
    from bench_eval import student_style as make
    d.mkdir(parents=True)
    out = []
    for dt in (0.1, 0.05, 0.01):
        out.append(make(d / f"student_style_{dt}.xlsx", dt))
        out.append(make(d / f"student_style_{dt}_functions.xlsx", dt, functions=True))
    return out


def handmade(d: Path) -> list[Path]:
    from handmade import team_workbook
    d.mkdir(parents=True)
    out = [team_workbook(d / "team.xlsx")]
    for m in ("fig22_burnout", "diameter_as_radius", "grams", "no_mass_drop", "drag_sign",
              "no_drag", "height_explicit", "feet"):
        out.append(team_workbook(d / f"team_{m}.xlsx", mistakes=[m]))
    out.append(team_workbook(d / "team_before.xlsx", cutoff="<"))
    out.append(team_workbook(d / "team_ndt.xlsx", time_style="ndt"))
    out.append(team_workbook(d / "team_hardcoded.xlsx", hard_code_apogee=True))
    return out


def make_inputs(root: Path) -> dict[str, list[Path]]:
    groups = {
        "keys": keys(root / "keys"),
        "roster": roster(root / "roster"),
        "handstyle": handstyle(root / "handstyle", False),
        "holdout": handstyle(root / "holdout", True),
        "hostile": hostile(root / "hostile"),
        "batch": batch(root / "batch"),
        "grids": grids(root / "grids"),
        "student_style": student_style(root / "student_style"),
        "handmade": handmade(root / "handmade"),
    }
    for group, paths in groups.items():
        if group != "hostile":      # a crafted file stays byte for byte as it was made
            for p in paths:
                _pin_save_time(p)
    return groups


_STAMP = re.compile(rb"(<dcterms:(?:created|modified)[^>]*>)[^<]*(</dcterms:(?:created|modified)>)")


def _pin_save_time(path: Path) -> None:
    """Give a built workbook a fixed save time, in docProps/core.xml and in its zip entries:
    validate draws its other input sets from the file's sha256, so a file built a second
    later would be graded on other sets, and two snapshots could not be compared."""
    import zipfile
    try:
        with zipfile.ZipFile(path) as z:
            entries = [(i, z.read(i.filename)) for i in z.infolist()]
    except (zipfile.BadZipFile, OSError):
        return
    tmp = path.with_name(path.name + ".pin")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as out:
        for info, data in entries:
            if info.filename == "docProps/core.xml":
                data = _STAMP.sub(rb"\g<1>2000-01-01T00:00:00Z\g<2>", data)
            fixed = zipfile.ZipInfo(info.filename, date_time=(2000, 1, 1, 0, 0, 0))
            fixed.compress_type = info.compress_type
            fixed.external_attr = info.external_attr
            out.writestr(fixed, data)
    os.replace(tmp, path)


# ------------------------------------------------------------------------------------------
# What is written per file


def _cell(rc) -> str:
    from openpyxl.utils import get_column_letter
    return f"{get_column_letter(rc[1])}{rc[0]}"


def _value(v) -> str:
    return f"{type(v).__name__} {v!r}"


def _failure(e: BaseException) -> str:
    return f"RAISES {type(e).__name__}: {e}\n"


def reader_text(wb) -> str:
    lines = [f"macros {wb.macros!r}", f"external_links {sorted(wb.external_links)!r}"]
    for name in sorted(wb.names):
        lines.append(f"name {name} = {wb.names[name]!r}")
    for key in sorted(wb.local_names):
        lines.append(f"local name {key!r} = {wb.local_names[key]!r}")
    for title, s in wb.sheets.items():
        lines.append(f"sheet {title!r} max_row {s.max_row} max_col {s.max_col}")
        for rc in sorted(s.constants):
            lines.append(f"  C {_cell(rc)} {_value(s.constants[rc])}")
        for rc in sorted(s.formulas):
            lines.append(f"  F {_cell(rc)} {s.formulas[rc]}")
        for rc in sorted(s.array_formulas):
            lines.append(f"  A {_cell(rc)}")
        for rc in sorted(s.cached):
            lines.append(f"  V {_cell(rc)} {_value(s.cached[rc])}")
    return "\n".join(lines) + "\n"


def evaluation_text(ev) -> str:
    lines = [f"engine {ev.engine}"]
    for attr in ("external_refs", "notes", "fallback_cells", "fallback_functions",
                 "unknown_cells", "blocked_files"):
        for item in getattr(ev, attr):
            lines.append(f"{attr} {item!r}")
    for sheet in sorted(ev.values, key=str):
        vals = ev.values[sheet]
        lines.append(f"sheet {sheet!r}")
        for rc in sorted(vals):
            lines.append(f"  {_cell(rc)} {_value(vals[rc])}")
    return "\n".join(lines) + "\n"


def _safe(name: str) -> str:
    clean = re.sub(r"[^A-Za-z0-9._-]", "_", name)[:60]
    if clean != name:
        clean += "-" + hashlib.sha256(name.encode()).hexdigest()[:8]
    return clean


def snapshot_file(path: Path, out: Path) -> str:
    """Write the snapshot of one file into ``out``; returns its line of INDEX.txt."""
    from rocketsheet.engine import evaluate
    from rocketsheet.xlsx.reader import read_workbook
    out.mkdir(parents=True, exist_ok=True)
    count = None
    try:
        wb = read_workbook(path)
        (out / "reader.txt").write_text(reader_text(wb))
        count = wb.formula_count
    except Exception as e:  # noqa: BLE001 - the snapshot records what happened
        wb = None
        (out / "reader.txt").write_text(_failure(e))
    engines = ["fast", "auto"]
    if count is not None and count <= FORMULAS_MAX_CELLS:
        engines.append("formulas")
    for engine in engines:
        if wb is None:
            continue
        try:
            text = evaluation_text(evaluate(wb, engine))
        except Exception as e:  # noqa: BLE001
            text = _failure(e)
        (out / f"{engine}.txt").write_text(text)
    runs = [("validate.txt", []), ("validate.json", ["--json"])]
    if (path.parent.parent / "teams.csv").exists():       # a roster build
        course = ["--roster", "../teams.csv", "--secret-file", "../secret.txt"]
        runs += [("validate_course.txt", course), ("validate_course.json", course + ["--json"])]
    for name, extra in runs:
        rc, so, se = _cli(["validate", "--timeout", TIMEOUT, *extra, "--", path.name],
                          path.parent)
        (out / name).write_text(f"exit {rc}\n--- stdout\n{so}--- stderr\n{se}")
    return (f"{count if count is not None else '-'} formula cells, engines "
            f"{','.join(engines) if wb is not None else '-'}")


def _job(args):
    path, out = args
    try:
        return snapshot_file(path, out)
    except Exception:  # noqa: BLE001
        return "SNAPSHOT FAILED\n" + traceback.format_exc()


# ------------------------------------------------------------------------------------------
# Commands that read no workbook, and calc


COMMANDS = {
    "help": ["--help"],
    "solve": ["solve"],
    "solve_json": ["solve", "--json"],
    "solve_burn_times": ["solve", "--burn-time", "2.16", "--burn-time", "1.65", "--json"],
    "solve_motor": ["solve", "--motor", "Estes_D12"],
    "solve_motor_json": ["solve", "--motor", "Estes_D12", "--json"],
    "solve_preset": ["solve", "--preset", "figure26", "--dt", "0.01"],
    "solve_bad_burn_time": ["solve", "--burn-time", "-1"],
    "solve_bad_dt": ["solve", "--dt", "2"],
    "solve_bad_mass": ["solve", "--propellant-mass", "5"],
    "solve_no_preset": ["solve", "--preset", "nosuch"],
    "solve_bad_config": ["solve", "--config", "bad.toml"],
    "solve_bad_motor": ["solve", "--motor", "bad.eng"],
    "build_bad_dt": ["build", "--dt", "0", "-o", "x.xlsx"],
    "build_tiny_dt": ["build", "--dt", "0.00001", "-o", "x.xlsx"],
    "build_bad_motor": ["build", "--motor", "bad.eng", "-o", "x.xlsx"],
    "build_exists": ["build", "-o", "exists.xlsx"],
    "build_roster_missing": ["build", "--roster", "nosuch.csv"],
    "flights": ["flights"],
    "flights_json_fit": ["flights", "--fit", "cd", "--json"],
    "flights_fm": ["flights", "--model", "fm", "--cd", "0.8"],
    "flights_motor": ["flights", "--motor", "Estes_D12"],
    "flights_monte_carlo": ["flights", "--monte-carlo", "300", "--seed", "3", "--json"],
    "flights_bad_range": ["flights", "--cd-range", "2", "1"],
    "flights_bad_motor": ["flights", "--motor", "bad.eng"],
    "presets": ["presets"],
    "inputs": ["inputs"],
    "validate_missing": ["validate", "nosuch.xlsx"],
    "validate_bad_parts": ["validate", "--parts", "nosuch", "nosuch.xlsx"],
    "validate_bad_weights": ["validate", "--weights", "bad.toml", "nosuch.xlsx"],
    "grade_nothing": ["grade"],
    "calc_missing": ["calc", "nosuch.xlsx"],
    "calc_both": ["calc", "--json", "--csv", "nosuch.xlsx"],
}
for _c in ("build", "validate", "grade", "calc", "solve", "flights", "presets", "inputs"):
    COMMANDS[f"help_{_c}"] = [_c, "--help"]


def commands(out: Path, keys_dir: Path) -> None:
    out.mkdir(parents=True)
    with tempfile.TemporaryDirectory() as tmp:
        d = Path(tmp)
        (d / "bad.toml").write_text("[inputs\nnot toml")
        (d / "bad.eng").write_text("; a bad curve\nD12 24 70 5 0.0211 0.0422 E\n0.1 5\n0.05 6\n")
        (d / "exists.xlsx").write_bytes(b"")
        for name, args in COMMANDS.items():
            rc, so, se = _cli(args, d)
            (out / f"{name}.txt").write_text(f"$ rocketsheet {' '.join(args)}\nexit {rc}\n"
                                             f"--- stdout\n{so}--- stderr\n{se}")
    from rocketsheet.xlsx.reader import read_workbook
    for key in ("key_dt0.1.xlsx", "motor_key.xlsx", "student.xlsx"):
        for fmt in ("--json", "--csv"):
            rc, so, se = _cli(["calc", fmt, key], keys_dir)
            (out / f"calc_{key}{fmt}.txt").write_text(f"exit {rc}\n--- stdout\n{so}"
                                                      f"--- stderr\n{se}")
        copy = keys_dir / f"recalculated_{key}"
        rc, so, se = _cli(["calc", "-o", copy.name, key], keys_dir)
        text = f"exit {rc}\n--- stdout\n{so}--- stderr\n{se}"
        if rc == 0:
            text += "--- the copy, read\n" + reader_text(read_workbook(copy))
            copy.unlink()
        (out / f"calc_{key}-o.txt").write_text(text)


def _csv_without_hashes(path: Path) -> str:
    """The grade sheet with its sha256 column blanked (a built file's bytes vary)."""
    import csv
    import io
    rows = list(csv.reader(path.open(newline="")))
    if rows and "sha256" in rows[0]:
        i = rows[0].index("sha256")
        for row in rows[1:]:
            row[i] = "-"
    buf = io.StringIO()
    csv.writer(buf, lineterminator="\n").writerows(rows)
    return buf.getvalue()


def grading(out: Path, root: Path) -> None:
    """``grade`` with feedback pages: hand-made teams, some hand-style and hostile files; and
    the roster's team files against their roster."""
    runs = {
        "class": (["hm"], [root / "handmade", root / "handstyle" / "c01_paper_like.xlsx",
                           root / "handstyle" / "c33_complete.xlsx",
                           root / "handstyle" / "w08_hardcoded.xlsx",
                           root / "hostile" / "empty.xlsx", root / "hostile" / "report.xlsx",
                           root / "hostile" / "circular.xlsx"], []),
        "roster": (["teams"], [root / "roster" / "teams"],
                   ["--roster", "teams.csv", "--secret-file", "secret.txt"]),
    }
    for name, (paths, sources, extra) in runs.items():
        with tempfile.TemporaryDirectory() as tmp:
            d = Path(tmp)
            (d / paths[0]).mkdir()
            for src in sources:
                if src.is_dir():
                    shutil.copytree(src, d / paths[0], dirs_exist_ok=True)
                else:
                    shutil.copy2(src, d / paths[0] / src.name)
            for f in ("teams.csv", "secret.txt"):
                shutil.copy2(root / "roster" / f, d / f)
            rc, so, se = _cli(["grade", *paths, "-o", "grades.csv", "--feedback", "fb",
                               "--timeout", TIMEOUT, "--jobs", "2", *extra], d)
            o = out / name
            o.mkdir(parents=True)
            (o / "grade.txt").write_text(f"exit {rc}\n--- stdout\n{so}--- stderr\n{se}")
            if (d / "grades.csv").exists():
                (o / "grades.csv").write_text(_csv_without_hashes(d / "grades.csv"))
            if (d / "similar.csv").exists():
                shutil.copy2(d / "similar.csv", o / "similar.csv")
            if (d / "fb").is_dir():
                shutil.copytree(d / "fb", o / "feedback")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("outdir", type=Path)
    ap.add_argument("--inputs", type=Path, default=None,
                    help="Keep the generated workbooks in this (new) folder.")
    ap.add_argument("--jobs", type=int, default=2, help="Files snapshot at once [2].")
    args = ap.parse_args(argv)
    if not CONSOLE.exists():
        raise SystemExit(f"run this with the Python of a venv that has rocketsheet installed "
                         f"({CONSOLE} is missing)")
    if args.outdir.exists():
        raise SystemExit(f"{args.outdir} exists; give a new folder")
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
    tmp = None
    if args.inputs is None:
        tmp = tempfile.TemporaryDirectory(prefix="snapshot-inputs-")
        root = Path(tmp.name)
    else:
        root = args.inputs
        root.mkdir(parents=True)
    try:
        groups = make_inputs(root.resolve())
        args.outdir.mkdir(parents=True)
        jobs = []
        for group, paths in groups.items():
            seen = set()
            for p in paths:
                rel = p.relative_to(root.resolve() / group)
                name = _safe(str(rel))
                assert name not in seen, name
                seen.add(name)
                jobs.append((group, str(rel), (p, args.outdir / group / name)))
        ctx = multiprocessing.get_context("fork")
        with concurrent.futures.ProcessPoolExecutor(args.jobs, mp_context=ctx) as pool:
            lines = list(pool.map(_job, [j[2] for j in jobs]))
        commands(args.outdir / "commands", root.resolve() / "keys")
        grading(args.outdir / "grade", root.resolve())
        index = [f"{group}/{rel!r}: {line}" for (group, rel, _), line in zip(jobs, lines)]
        index.append(f"{len(jobs)} files; formulas.ExcelModel on the files of at most "
                     f"{FORMULAS_MAX_CELLS} formula cells")
        (args.outdir / "INDEX.txt").write_text("\n".join(index) + "\n")
        failed = [line for line in lines if line.startswith("SNAPSHOT FAILED")]
        for line in failed:
            print(line, file=sys.stderr)
        print(f"{len(jobs)} files snapshot into {args.outdir}")
        return 1 if failed else 0
    finally:
        import cliserver
        cliserver.close()
        if tmp is not None:
            tmp.cleanup()


if __name__ == "__main__":
    sys.exit(main())
