"""Grading a class: every file in its own worker, with a time and a memory limit.

Each result is written as it finishes: the whole CSV, in input order, goes to a temporary file
that is renamed over the old one, so an interrupt leaves a valid CSV of everything done so
far. Rerunning with the same output skips files already graded (keyed by content hash) unless
``regrade`` is asked for. Input files are opened read-only and never modified.
"""

from __future__ import annotations

import csv
import hashlib
import multiprocessing as mp
import os
import signal
import tempfile
import time
import tomllib
from pathlib import Path

from .errors import RocketsheetError, UnreadableWorkbook
from .validate import DEFAULT_WEIGHTS, Tolerances

CSV_FIELDS = ("file", "sha256", "programmer", "verdict", "score", "failed_checks",
              "apogee_found_m", "apogee_expected_m", "engine", "error")
#: What a folder contributes: every regular file but hidden ones and lock files (~$...).
SKIP_PREFIXES = (".", "~$")


class GradeError(RocketsheetError):
    """The grading run cannot start."""


def load_weights(path: str | Path) -> dict:
    """Part weights and the parts graded (issue 9's rubric file), as one dict."""
    from .grading.rubric import RubricError, load_rubric
    try:
        r = load_rubric(path)
    except RubricError as e:
        raise GradeError(str(e)) from None
    return dict(r.weight, parts=r.parts)


def check_file(path: str | Path, engine: str = "auto", tol: Tolerances = Tolerances(),
               convert_ods: bool = False):
    """(report, None) for a file that was evaluated, or (None, one-line error)."""
    from .evaluate import EvaluationError
    from .validate import validate
    p = Path(path)
    try:
        if convert_ods and p.suffix.lower() == ".ods":
            return _check_ods(p, engine, tol)
        return validate(p, engine, tol), None
    except (UnreadableWorkbook, EvaluationError) as e:
        return None, str(e)
    except RecursionError:
        return None, f"{p.name}: formulas nested too deeply to evaluate"
    except MemoryError:
        return None, f"{p.name} is too large: it needs more memory than allowed"
    except Exception as e:  # the last guard: a bad file must never crash a batch
        return None, f"{p.name} could not be checked ({type(e).__name__}: {str(e)[:100]})"


def _check_ods(p: Path, engine: str, tol: Tolerances):
    import zipfile

    from . import libreoffice
    from .validate import validate
    from .workbook import MAX_UNCOMPRESSED_BYTES, _check_path
    _check_path(p)
    if not zipfile.is_zipfile(p):
        raise UnreadableWorkbook(f"{p.name} is not an OpenDocument spreadsheet")
    with zipfile.ZipFile(p) as z:
        if sum(i.file_size for i in z.infolist()) > MAX_UNCOMPRESSED_BYTES:
            raise UnreadableWorkbook(f"{p.name} is too large")
    try:
        with tempfile.TemporaryDirectory(prefix="rocketsheet-ods-") as tmp:
            out = libreoffice.convert(p, tmp, "xlsx")
            rep = validate(out, engine, tol)
            rep.path = p
            rep.notes.append("converted from .ods with LibreOffice")
            return rep, None
    except libreoffice.LibreOfficeMissing as e:
        raise UnreadableWorkbook(f"{p.name}: {e}") from None
    except (RuntimeError, OSError) as e:
        raise UnreadableWorkbook(f"{p.name}: LibreOffice could not convert it ({e})") from None


def sha256(path: Path) -> str:
    h = hashlib.sha256()
    with open(path, "rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def expand(paths, output: Path) -> list[Path]:
    """Files to grade, in order: each file as given, each folder's files sorted by name."""
    out: list[Path] = []
    seen = set()
    for raw in paths:
        p = Path(raw)
        if p.is_dir():
            items = sorted(x for x in p.iterdir()
                           if x.is_file() and not x.name.startswith(SKIP_PREFIXES))
        else:
            items = [p]
        for x in items:
            try:
                same = x.exists() and output.exists() and x.samefile(output)
            except OSError:
                same = False
            key = str(x.resolve()) if x.exists() else str(x)
            if same or key in seen:
                continue
            seen.add(key)
            out.append(x)
    return out


def _row_for(path: Path, digest: str, rep, error: str | None, weights) -> dict:
    if error:
        verdict = "timed out" if error.startswith("timed out") else \
            "too large" if "too large" in error else "error"
        return {"file": str(path), "sha256": digest, "programmer": "", "verdict": verdict,
                "score": 0, "failed_checks": "", "apogee_found_m": "",
                "apogee_expected_m": "", "engine": "", "error": error}
    if weights and weights.get("parts"):
        rep.parts = tuple(weights["parts"])     # the rubric file's [parts]
    return {
        "file": str(path), "sha256": digest, "programmer": rep.programmer,
        "verdict": "pass" if rep.passed else "fail", "score": rep.score(weights),
        "failed_checks": "; ".join(c.name for c in rep.failed),
        "apogee_found_m": "" if rep.apogee_found_m is None else f"{rep.apogee_found_m:.6f}",
        "apogee_expected_m": "" if rep.apogee_expected_m is None
        else f"{rep.apogee_expected_m:.6f}",
        "engine": rep.engine, "error": "",
    }


def _worker(path: str, digest: str, engine: str, tol: Tolerances, memory_mb: int,
            weights, convert_ods: bool, conn) -> None:
    """Run in a child process: limit memory, check the file, send back one CSV row.

    The parent watches the worker's resident memory and stops it past ``memory_mb``; the
    address-space limit here is only a backstop, well above that, because code that meets a
    failed allocation may hang rather than fail.
    """
    try:
        import resource
        limit = (memory_mb + BACKSTOP_MB) * 2**20
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    except (ImportError, ValueError, OSError):
        pass
    try:
        rep, error = check_file(path, engine, tol, convert_ods)
        row = _row_for(Path(path), digest, rep, error, weights)
    except MemoryError:
        row = _row_for(Path(path), digest, None,
                       f"{Path(path).name} is too large: over the {memory_mb} MB memory limit",
                       weights)
    try:
        conn.send(row)
    finally:
        conn.close()


#: Address space a worker may take beyond its resident-memory limit (a backstop).
BACKSTOP_MB = 1024


def _rss_mb(pid: int) -> float:
    """Resident memory of a process, MB (0 where /proc is not there)."""
    try:
        with open(f"/proc/{pid}/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20
    except (OSError, ValueError, IndexError):
        return 0.0


def _read_previous(output: Path) -> dict[str, dict]:
    if not output.exists():
        return {}
    try:
        with open(output, newline="", encoding="utf-8") as f:
            rows = list(csv.DictReader(f))
    except (OSError, UnicodeDecodeError, csv.Error):
        return {}
    return {r["sha256"]: r for r in rows if r.get("sha256") and r.get("verdict")
            not in ("timed out",)}


def _write_atomic(output: Path, rows: list[dict]) -> None:
    parent = output.parent if str(output.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=".grades-", suffix=".csv.part", dir=parent)
    try:
        with os.fdopen(fd, "w", newline="", encoding="utf-8") as f:
            w = csv.DictWriter(f, CSV_FIELDS)
            w.writeheader()
            w.writerows(rows)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, output)
    finally:
        if os.path.exists(tmp):
            os.unlink(tmp)


def _warm_up() -> None:
    """Import what every worker needs once, before forking, so no child pays for it."""
    from . import evaluate, solver, validate  # noqa: F401
    evaluate.parse("=IF(A1<=B1,SUM(C1:C2),0)")


def grade_files(paths, output, *, engine: str = "auto", tol: Tolerances = Tolerances(),
                jobs: int | None = None, timeout_s: float = 60.0, memory_mb: int = 2048,
                weights: dict | None = None, regrade: bool = False, convert_ods: bool = False,
                progress: bool = False) -> str:
    """Grade every file; returns the closing summary. The CSV is kept valid throughout."""
    output = Path(output)
    if output.is_dir():
        raise GradeError(f"{output} is a directory; give a CSV file name")
    if not (output.parent if str(output.parent) else Path(".")).is_dir():
        raise GradeError(f"folder {output.parent} does not exist")
    files = expand(paths, output)
    if not files:
        raise GradeError("no files to grade in " + ", ".join(map(str, paths)))
    previous = {} if regrade else _read_previous(output)
    digests: list[str] = []
    for f in files:
        try:
            digests.append(sha256(f) if f.is_file() else "")
        except OSError:
            digests.append("")
    rows: list[dict | None] = [None] * len(files)
    todo = []
    skipped = 0
    for i, (f, d) in enumerate(zip(files, digests)):
        if d and d in previous:
            rows[i] = dict(previous[d], file=str(f))
            skipped += 1
        elif not d:
            _, err = check_file(f)   # missing, a directory, unreadable: a one-line error
            rows[i] = _row_for(f, "", None, err or f"{f}: cannot be read", weights)
        else:
            todo.append(i)
    _write_atomic(output, [r for r in rows if r is not None])
    jobs = jobs or os.cpu_count() or 1
    _warm_up()
    ctx = mp.get_context("fork") if "fork" in mp.get_all_start_methods() else mp.get_context()
    running: dict[int, tuple] = {}
    queue = list(todo)
    done = 0
    bar = None
    if progress:
        import click
        bar = click.progressbar(length=len(todo), label="grading", file=None)
        bar.__enter__()
    try:
        while queue or running:
            while queue and len(running) < jobs:
                i = queue.pop(0)
                recv, send = ctx.Pipe(duplex=False)
                proc = ctx.Process(target=_worker, args=(
                    str(files[i]), digests[i], engine, tol, memory_mb, weights, convert_ods,
                    send), daemon=True)
                proc.start()
                send.close()
                running[i] = (proc, recv, time.monotonic())
            time.sleep(0.01)
            for i in list(running):
                proc, recv, started = running[i]
                row = None
                if recv.poll():
                    try:
                        row = recv.recv()
                    except (EOFError, OSError):
                        row = None
                    proc.join(5)
                elif not proc.is_alive():
                    proc.join()
                    code = proc.exitcode
                    why = (f"{files[i].name} is too large: the worker ran out of memory"
                           if code in (-signal.SIGKILL, -signal.SIGSEGV, 1) else
                           f"{files[i].name}: the worker stopped (exit code {code})")
                    row = _row_for(files[i], digests[i], None, why, weights)
                elif time.monotonic() - started > timeout_s:
                    proc.kill()
                    proc.join()
                    row = _row_for(files[i], digests[i], None,
                                   f"timed out after {timeout_s:g} s", weights)
                elif _rss_mb(proc.pid) > memory_mb:
                    proc.kill()
                    proc.join()
                    row = _row_for(files[i], digests[i], None,
                                   f"{files[i].name} is too large: it needed more than "
                                   f"{memory_mb} MB of memory", weights)
                if row is None:
                    continue
                recv.close()
                del running[i]
                rows[i] = row
                done += 1
                _write_atomic(output, [r for r in rows if r is not None])
                if bar is not None:
                    bar.update(1)
    finally:
        for proc, recv, _ in running.values():
            proc.kill()
            proc.join()
        if bar is not None:
            bar.__exit__(None, None, None)
    final = [r for r in rows if r is not None]
    verdicts = [r["verdict"] for r in final]
    parts = [f"{verdicts.count(v)} {v}" for v in ("pass", "fail", "error", "timed out",
                                                  "too large") if verdicts.count(v)]
    return (f"graded {len(final)} file(s) into {output}: {', '.join(parts)}"
            + (f" ({skipped} already graded, skipped)" if skipped else ""))
