"""Checking one file for the CLI and the batch grader: a bad file versus a bug of ours.

``run_validate`` returns ``(report, None)`` for a file that was evaluated and
``(None, one-line error)`` for a file that cannot be read or evaluated, and raises
:class:`InternalError` (exit code 3) when the exception came from our own code.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import UnreadableWorkbook
from ..evaluate import EvaluationError
from . import ValidatorBug, validate
from .report import Tolerances

InternalError = ValidatorBug


def run_validate(path, engine: str = "auto", tol: Tolerances = Tolerances(), rubric=None,
                 convert_ods: bool = False):
    p = Path(path)
    try:
        if convert_ods and p.suffix.lower() == ".ods":
            return _ods(p, engine, tol, rubric), None
        return validate(p, engine, tol, rubric), None
    except (UnreadableWorkbook, EvaluationError) as e:
        return None, str(e)
    except RecursionError:
        return None, f"{p.name}: formulas nested too deeply to evaluate"
    except MemoryError:
        return None, f"{p.name} is too large: it needs more memory than allowed"
    except Exception as e:  # noqa: BLE001 - the line between a bad file and a bug
        raise ValidatorBug(f"{p.name}: internal error in the validator ({type(e).__name__}: "
                           f"{str(e)[:120]}); please report it with the file") from e


def _ods(p: Path, engine, tol, rubric):
    import tempfile
    import zipfile

    from .. import libreoffice
    from ..workbook import MAX_UNCOMPRESSED_BYTES, _check_path
    _check_path(p)
    if not zipfile.is_zipfile(p):
        raise UnreadableWorkbook(f"{p.name} is not an OpenDocument spreadsheet")
    with zipfile.ZipFile(p) as z:
        if sum(i.file_size for i in z.infolist()) > MAX_UNCOMPRESSED_BYTES:
            raise UnreadableWorkbook(f"{p.name} is too large")
    try:
        with tempfile.TemporaryDirectory(prefix="rocketsheet-ods-") as tmp:
            out = libreoffice.convert(p, tmp, "xlsx")
            rep = validate(out, engine, tol, rubric)
            rep.path = p
            rep.notes.append("converted from .ods with LibreOffice")
            return rep
    except libreoffice.LibreOfficeMissing as e:
        raise UnreadableWorkbook(f"{p.name}: {e}") from None
    except (RuntimeError, OSError) as e:
        raise UnreadableWorkbook(f"{p.name}: LibreOffice could not convert it ({e})") from None
