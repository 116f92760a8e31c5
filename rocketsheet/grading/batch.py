"""Grading a class: every file in its own worker, with a time and a memory limit.

Everything that reads a submission (its hash included) runs in the worker; the parent only
lists folders (without following symbolic links) and writes the CSV. Each result is written as
it finishes: the whole CSV, in input order, goes to a temporary file that is renamed over the
old one, so an interrupt leaves a valid CSV of everything done so far. Rerunning with the same
output skips files already graded with the same settings (keyed by content hash and by every
setting that changes a grade) unless ``regrade`` is asked for. Input files are opened read-only
and never modified. Every field of the CSV goes through :func:`rocketsheet.safetext.csv_field`.
"""

from __future__ import annotations

import csv
import dataclasses
import errno
import hashlib
import io
import json
import os
import stat
from dataclasses import dataclass, field
from pathlib import Path

from .. import __version__
from ..errors import GradeError
from ..xlsx import safetext, split
from ..xlsx.atomic import replacing
from ..xlsx.limits import MAX_FILE_BYTES, file_kind
from . import ledger, worker
from .collect import Item, collect
from .outcome import check_outcome
from .report import Tolerances
from .worker import Outcome

CSV_FIELDS = ("file", "sha256", "programmer", "verdict", "score", "failed_checks",
              "apogee_found_m", "apogee_expected_m", "engine", "settings", "error")
#: Longest text kept per CSV field, characters (anything else: safetext.MAX_CSV_CHARS).
FIELD_CHARS = {"programmer": 200, "failed_checks": 300, "error": 1000}
#: Verdict of a row, by kind of outcome.
VERDICTS = {"unusable": "error", "died": "error", "too large": "too large",
            "timed out": "timed out", "internal": "internal error"}
#: Verdicts a rerun does not reuse: they depend on the limits or on a bug, not on the file.
NOT_KEPT = ("timed out", "too large", "internal error")


def load_weights(path: str | Path):
    """The rubric of a weights file (``[weights]`` part weights, ``[parts]`` the parts
    graded; see grading/rubric.py), or GradeError with one line."""
    from ..errors import RubricError
    from .rubric import load_rubric
    try:
        return load_rubric(path)
    except RubricError as e:
        raise GradeError(str(e)) from None


# ------------------------------------------------------------------------------------------
# One file of a batch, in a worker


def as_rubric(weights) -> "Rubric":
    """A Rubric from a Rubric, a dict of part weights (``parts`` optional), or None."""
    from .rubric import Rubric
    if weights is None or isinstance(weights, Rubric):
        return weights or Rubric()
    w = dict(weights)
    parts = w.pop("parts", None)
    rubric = Rubric().with_weights(w)
    return rubric.with_parts(parts) if parts else rubric


def settings_key(engine: str, tol: Tolerances, rubric, convert_ods: bool,
                 extra: dict | None = None) -> str:
    """A short digest of every setting that changes a grade (tolerances, the rubric's parts
    and weights, the engine, .ods conversion, the version)."""
    rubric = as_rubric(rubric)
    tol_data = dataclasses.asdict(tol) if dataclasses.is_dataclass(tol) else repr(tol)
    data = {"engine": engine, "tol": tol_data, "parts": list(rubric.parts),
            "weights": dict(sorted(rubric.weight.items())),
            "convert_ods": convert_ods, "version": __version__, **(extra or {})}
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()
                          ).hexdigest()[:16]


def _open_and_hash(path: Path) -> tuple[str, Outcome | None]:
    """(sha256, None) of a regular file, opened without following a symbolic link and
    without blocking; or ("", the Outcome that says why it is not one)."""
    flags = (os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOFOLLOW", 0)
             | getattr(os, "O_CLOEXEC", 0))
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        return "", Outcome("unusable", message=f"{path}: no such file")
    except OSError as e:
        if e.errno == errno.ELOOP:
            return "", Outcome("unusable", message=f"{path} is a symbolic link; links are "
                                                   "not followed")
        return "", Outcome("unusable", message=f"{path}: cannot be read ({e.strerror})")
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            return "", Outcome("unusable", message=f"{path} is {file_kind(st.st_mode)}, "
                                                   "not a workbook file")
        if st.st_size > MAX_FILE_BYTES:
            return "", Outcome("too large", message=(
                f"{path.name} is too large: {st.st_size / 2**20:.0f} MB > "
                f"{MAX_FILE_BYTES / 2**20:.0f} MB"))
        h = hashlib.sha256()
        while block := os.read(fd, 1 << 20):
            h.update(block)
        return h.hexdigest(), None
    finally:
        os.close(fd)


def _grade_work(note, path, previous_keys, key, engine, tol, rubric, convert_ods,
                course=None) -> Outcome:
    """One file's CSV row; with ``course``, (row, the report as validate --json with the
    course extras, or None) for the batch-level outputs (grading/course.py)."""
    p = Path(path)
    digest, problem = _open_and_hash(p)
    note(digest)
    if problem is not None:
        row = _row(p, digest, problem, key)
        return Outcome("ok", row if course is None else (row, None))
    if (digest, key) in previous_keys:
        return Outcome("ok", None)             # graded before with these settings
    out = check_outcome(p, engine, tol, convert_ods, course, rubric)
    if course is None or out.kind != "ok":
        row = _row(p, digest, out, key)
        return Outcome("ok", row if course is None else (row, None))
    from .submission import submission_json
    rep, extras = out.value
    return Outcome("ok", (_row(p, digest, Outcome("ok", rep), key),
                          submission_json(rep, extras)))


def reworded(row: dict, path: Path) -> dict:
    """An earlier run's row reused for ``path`` (same content, same settings), its messages
    naming ``path`` where they named the file it was graded as."""
    import re
    old = str(row.get("file", ""))
    out = dict(row, file=str(path))
    if not old or old == str(path):
        return out
    old_name = Path(old).name
    name_re = re.compile(rf"(?<![\w.-]){re.escape(old_name)}(?![\w.-])") if old_name else None
    for k in ("error", "failed_checks"):
        text = str(out.get(k) or "")
        text = text.replace(old, str(path))
        if name_re is not None:
            text = name_re.sub(lambda m: path.name, text)
        out[k] = text
    return out


def cap_names(names: list[str], limit: int = FIELD_CHARS["failed_checks"]) -> str:
    """Names joined by "; " up to about ``limit`` characters, then how many more."""
    out: list[str] = []
    used = 0
    for i, name in enumerate(names):
        if out and used + 2 + len(name) > limit - 30:
            return "; ".join(out) + f"; … and {len(names) - i} more ({len(names)} failed)"
        out.append(safetext.cap(name, limit - 30))
        used += len(out[-1]) + (2 if i else 0)
    return "; ".join(out)


def _row(path: Path, digest: str, out: Outcome, key: str) -> dict:
    """One CSV row; the score is the report's own, under the rubric it was checked with."""
    if out.kind != "ok":
        return {"file": str(path), "sha256": digest, "programmer": "",
                "verdict": VERDICTS.get(out.kind, "error"), "score": f"{0:.1f}",
                "failed_checks": "", "apogee_found_m": "", "apogee_expected_m": "",
                "engine": "", "settings": key, "error": out.message}
    rep = out.value
    return {
        "file": str(path), "sha256": digest, "programmer": rep.programmer,
        "verdict": "pass" if rep.passed else "fail", "score": f"{rep.score():.1f}",
        "failed_checks": cap_names([c.name for c in rep.failed]),
        "apogee_found_m": "" if rep.apogee_found_m is None else f"{rep.apogee_found_m:.6f}",
        "apogee_expected_m": "" if rep.apogee_expected_m is None
        else f"{rep.apogee_expected_m:.6f}",
        "engine": rep.engine, "settings": key, "error": "",
    }


# ------------------------------------------------------------------------------------------
# The CSV


def _read_previous(output: Path, regrade: bool = False) -> list[dict]:
    """The rows of an earlier run ([] when there is none, or with ``regrade``). GradeError
    when the file is there but is not a grade sheet (it is never overwritten then), or when
    its rows cannot be read back and ``regrade`` was not asked for."""
    if not output.exists():
        return []
    old = csv.field_size_limit(safetext.CSV_FIELD_SIZE_LIMIT)
    try:
        with open(output, newline="", encoding="utf-8") as f:
            header = next(csv.reader([f.readline(64 * 1024)]), [])
            if header and not {"sha256", "verdict"} <= set(header):
                raise GradeError(f"{output} exists and is not a grade sheet; give another -o")
            if regrade:
                return []
            f.seek(0)
            return list(csv.DictReader(f))
    except (OSError, UnicodeDecodeError, csv.Error) as e:
        raise GradeError(f"{output} exists but cannot be read as a grade sheet ({e}); give "
                         "another -o, or --regrade to replace it") from None
    finally:
        csv.field_size_limit(old)


def _write_atomic(output: Path, rows: list[dict]) -> None:
    """The grade sheet replaced by ``rows``, recorded as ours (grading/ledger.py) before and
    after the replacement."""
    buf = io.StringIO(newline="")
    w = csv.DictWriter(buf, CSV_FIELDS, extrasaction="ignore")
    w.writeheader()
    for row in rows:
        w.writerow({k: safetext.csv_field(row.get(k, ""), FIELD_CHARS.get(
            k, safetext.MAX_CSV_CHARS)) for k in CSV_FIELDS})
    text = buf.getvalue()
    new = hashlib.sha256(text.encode("utf-8")).hexdigest()
    now = ledger.digest(output) if ledger.written_by_us(output) else None
    ledger.remember(output, [new] + ([now] if now else []))
    with replacing(output, ".grades-", ".csv.part", newline="", encoding="utf-8") as f:
        f.write(text)
    ledger.remember(output, [new])


# ------------------------------------------------------------------------------------------
# The batch


def _warm_up() -> None:
    """Import what every worker needs once, before forking, so no child pays for it."""
    from .. import grading  # noqa: F401
    from ..engine import core  # noqa: F401
    from ..engine.parse import parse
    from ..model import solver  # noqa: F401
    from . import diagnose  # noqa: F401
    parse("=IF(A1<=B1,SUM(C1:C2),0)")


@dataclass
class BatchResult:
    output: Path
    rows: list = field(default_factory=list)
    skipped_done: int = 0                      #: graded before with the same settings
    skipped_other: dict = field(default_factory=dict)   #: suffix -> files not spreadsheets
    extra: str = ""                            #: the course outputs' line (grading/course.py)
    kept: int = 0                              #: rows of earlier runs kept (other files)
    note: str = ""                             #: why no earlier run was read, if one was there

    @property
    def internal_errors(self) -> list[str]:
        return [r["file"] for r in self.rows if r["verdict"] == "internal error"]

    def summary(self) -> str:
        verdicts = [r["verdict"] for r in self.rows]
        parts = [f"{verdicts.count(v)} {v}" for v in ("pass", "fail", "error", "timed out",
                                                      "too large", "internal error")
                 if verdicts.count(v)]
        text = (f"graded {len(self.rows)} file(s) into {self.output}: {', '.join(parts)}"
                + (f" ({self.skipped_done} already graded, skipped)"
                   if self.skipped_done else ""))
        if self.skipped_other:
            n = sum(self.skipped_other.values())
            kinds = ", ".join(f"{k} {safetext.terminal(s, 40)}"
                              for s, k in sorted(self.skipped_other.items()))
            text += (f"\nskipped {n} file(s) that are not spreadsheets ({kinds}); name a file "
                     "to grade it anyway")
        if self.kept:
            text += f"\nkept {self.kept} row(s) of earlier runs for files not graded now"
        return text + self.note + self.extra


def _earlier_rows(output: Path, paths, regrade: bool) -> tuple[list[dict], str]:
    """(rows of the earlier run to reuse or keep, a note on why there are none). Only a grade
    sheet rocketsheet wrote there is read, never one inside a graded folder (that one is
    replaced). Any other grade sheet is replaced only with ``regrade``: GradeError without."""
    if not output.exists():
        return [], ""
    if any(ledger.inside(Path(p), output) for p in paths if Path(p).is_dir()):
        _read_previous(output, True)           # still refuses a file that is no grade sheet
        return [], (f"\n{output} lies inside a graded folder: not read as an earlier run "
                    "(every file graded), and not graded itself")
    if not ledger.written_by_us(output):
        _read_previous(output, regrade)        # refuses a sheet it cannot read, as before
        if not regrade:
            raise GradeError(f"{output} is not a grade sheet rocketsheet wrote there (or it "
                             "was changed since), so it is not trusted as an earlier run: "
                             "give --regrade to grade every file again and replace it, or "
                             "another -o")
        return [], ""
    return _read_previous(output, False), ""


def grade_batch(paths, output, *, engine: str = "auto", tol: Tolerances = Tolerances(),
                jobs: int | None = None, timeout_s: float = 60.0, memory_mb: int = 2048,
                weights=None, regrade: bool = False,
                convert_ods: bool = False, settings_extra: dict | None = None,
                on_progress=None, course=None, after=None, on_wait=None) -> BatchResult:
    """Grade every file; the CSV is kept valid throughout. ``on_progress(done, total)`` is
    called as files finish. ``weights``: a Rubric (load_weights), a dict of part weights, or
    None for the default rubric. ``course`` (grading.submission.CourseOptions) checks each file
    against its team; ``after(files, rows, reports)`` writes the batch-level outputs
    (grading.course.BatchOutputs: feedback pages, LMS gradebook, copies) and returns a line
    for the summary. Another run on the same CSV is waited for (``on_wait(message)`` says
    so); the rows of an earlier run for files not graded now are kept."""
    output = Path(output)
    if output.is_dir():
        raise GradeError(f"{output} is a directory; give a CSV file name")
    folder = output.parent if str(output.parent) else Path(".")
    try:
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise GradeError(f"cannot make the folder {folder} of {output}: "
                         f"{e.strerror or e}") from None
    with ledger.Lock(output, on_wait):
        return _grade_locked(paths, output, engine, tol, jobs, timeout_s, memory_mb, weights,
                             regrade, convert_ods, settings_extra, on_progress, course, after)


def _grade_locked(paths, output, engine, tol, jobs, timeout_s, memory_mb, weights, regrade,
                  convert_ods, settings_extra, on_progress, course, after) -> BatchResult:
    items, skipped_other = collect(paths, output)
    if not items:
        raise GradeError("no files to grade in " + ", ".join(map(str, paths))
                         + ("" if not skipped_other else " (only files that are not "
                            "spreadsheets; name one to grade it)"))
    earlier, note = _earlier_rows(output, paths, regrade)
    rubric = as_rubric(weights)
    key = settings_key(engine, tol, rubric, convert_ods, settings_extra)
    reuse = not (regrade or (course is not None and course.regrade_all))
    previous = {(r.get("sha256"), r.get("settings")): r for r in earlier
                if reuse and r.get("sha256") and r.get("verdict") not in NOT_KEPT
                and not r.get("error", "").startswith(worker.DIED)}
    ours = {str(item.path) for item in items} | {          # as the CSV writes them
        safetext.csv_field(str(item.path), safetext.MAX_CSV_CHARS) for item in items}
    kept = [r for r in earlier if r.get("file") not in ours]
    result = BatchResult(output, skipped_other=skipped_other, kept=len(kept), note=note)
    rows: list[dict | None] = [None] * len(items)
    reports: list[dict | None] = [None] * len(items)   # with course: validate --json dicts
    todo = []
    for i, item in enumerate(items):
        if item.problem:
            rows[i] = _row(item.path, "", Outcome("unusable", message=item.problem), key)
        else:
            todo.append(i)

    def write() -> None:
        _write_atomic(output, kept + [r for r in rows if r is not None])
    write()
    jobs = jobs or os.cpu_count() or 1
    _warm_up()
    keys = frozenset(previous)
    running: dict[int, worker.Job] = {}
    queue = list(todo)
    done = 0
    # several workers at once keep the cores busy: none of them reads in two processes
    with worker.stop_on_sigterm(), split.one_process(jobs > 1 and len(todo) > 1):
        try:
            while queue or running:
                while queue and len(running) < jobs:
                    i = queue.pop(0)
                    running[i] = worker.Job(
                        _grade_work, (str(items[i].path), keys, key, engine, tol, rubric,
                                      convert_ods, course),
                        label=items[i].path.name, timeout_s=timeout_s, memory_mb=memory_mb)
                worker.wait_any(running.values())
                for i in list(running):
                    out = running[i].poll()
                    if out is None:
                        continue
                    del running[i]
                    digest = out.notes[0] if out.notes else ""
                    if out.kind == "ok" and out.value is None:
                        rows[i] = reworded(previous[(digest, key)], items[i].path)
                        result.skipped_done += 1
                    elif out.kind == "ok" and course is not None:
                        rows[i], reports[i] = out.value
                    elif out.kind == "ok":
                        rows[i] = out.value
                    else:
                        rows[i] = _row(items[i].path, digest, out, key)
                    done += 1
                    write()
                    if on_progress is not None:
                        on_progress(done, len(todo))
        finally:
            for job in running.values():
                job.kill()
    result.rows = [r for r in rows if r is not None]
    if after is not None:
        result.extra = after([item.path for item in items], rows, reports)
    return result


def expand(paths, output) -> list[Path]:
    """The paths a batch would grade, in order (see collect.collect for the items)."""
    return [item.path for item in collect(paths, Path(output))[0]]


def sha256(path: str | Path) -> str:
    """SHA-256 of a regular file, hex (opened without following a link or blocking)."""
    digest, problem = _open_and_hash(Path(path))
    if problem is not None:
        raise OSError(problem.message)
    return digest


def grade_files(paths, output, *, progress: bool = False, **kw) -> str:
    """Grade every file; returns the closing summary (see :func:`grade_batch`)."""
    return grade_batch(paths, output, **kw).summary()


__all__ = ["grade_batch", "grade_files",
           "load_weights", "settings_key", "cap_names", "GradeError", "BatchResult",
           "CSV_FIELDS", "Item", "collect", "expand", "sha256"]
