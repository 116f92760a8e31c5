"""The batch-level course outputs, run once after a class is graded.

:class:`BatchOutputs` is called by the grader with the file list, the CSV rows and the
``validate --json`` dicts of the files (None for a file that could not be checked). It writes
the feedback pages and the class summary, the LMS gradebook, and ``similar.csv``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

from . import feedback, summary
from .page import MARKER, plain
from .similarity import find_pairs, write_similar_csv


#: Longest page base name, bytes (room for ".html", a temporary ".part" and a leading dot
#: within a file system's 255-byte name).
MAX_PAGE_NAME_BYTES = 120
#: A long name keeps this many bytes of its stem, then a hash of its path.
KEPT_STEM_BYTES = 60


def _short(text: str, limit: int) -> str:
    return text.encode("utf-8")[:limit].decode("utf-8", "ignore")


def page_names(files: list[Path]) -> list[str]:
    """A feedback base name per file, unique (case aside) and bounded: the file's name, or,
    where that is too long or shared with another file's, its first bytes and a short hash
    of its path as graded (so s2/rocket.xlsx and s3/rocket.xlsx, or two long names alike at
    the start, never share a page)."""
    import hashlib
    counts: dict[str, int] = {}
    for f in files:
        counts[f.name.lower()] = counts.get(f.name.lower(), 0) + 1
    out, seen = [], set()
    for f in files:
        name = f.name
        if len(name.encode("utf-8")) > MAX_PAGE_NAME_BYTES or counts[name.lower()] > 1 \
                or name.lower() in seen or name.lower() in ("summary.html", "summary.txt"):
            digest = hashlib.sha256(str(f).encode("utf-8", "surrogateescape")).hexdigest()
            name = f"{_short(f.stem, KEPT_STEM_BYTES)}-{digest[:10]}"
            k = 1
            while name.lower() in seen:
                k += 1
                name = f"{_short(f.stem, KEPT_STEM_BYTES)}-{digest[:10]}-{k}"
        seen.add(name.lower())
        out.append(name)
    return out


def _write_ours(path: Path, text: str) -> bool:
    """Write a page unless a file that is not one of ours is there (then False)."""
    if path.exists():
        try:
            head = path.read_text(encoding="utf-8", errors="replace")[:200]
        except OSError:
            return False
        if MARKER not in head:
            return False
    tmp = path.with_name("." + path.name + ".part")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)
    return True


def newest_per_team(files: list[Path], reports: list[dict]) -> tuple[list[int], list[str]]:
    """(indexes of the files that count, notes on the others): of several files matched to one
    roster team by their names, the newest (modification time) counts in the summary."""
    by_team: dict[str, list[int]] = {}
    counted = []
    for i, d in enumerate(reports):
        r = (d.get("course") or {}).get("roster") or {}
        if r.get("team") and r.get("team_from") == "file name":
            by_team.setdefault(r["team"], []).append(i)
        else:
            counted.append(i)
    notes = []
    for team, idx in by_team.items():
        def mtime(i):
            try:
                return (files[i].stat().st_mtime, files[i].name)
            except OSError:
                return (0.0, files[i].name)
        idx = sorted(idx, key=mtime)
        counted.append(idx[-1])
        notes += [f"{files[i].name}: superseded by {files[idx[-1]].name} (team {team})"
                  for i in idx[:-1]]
    return sorted(counted), notes


@dataclass
class BatchOutputs:
    feedback_dir: Path | None = None
    no_expected: bool = False
    lms: str | None = None
    lms_output: Path | None = None
    lms_column: str = "Rocket apogee"
    points: float = 100.0
    similar_csv: Path | None = None
    roster: object = None
    #: what could not be written, one line each (our bugs: the run's exit code says so)
    failed: list = field(default_factory=list)

    def __call__(self, files: list[Path], rows: list, reports: list) -> str:
        from .lms import canvas_csv, moodle_csv, pick_newest
        ds = []
        for f, row, r in zip(files, rows, reports):
            if r is None:
                r = feedback.error_report(str(f), (row or {}).get("error") or "not checked")
            ds.append(r)
        lines = []
        superseded: list[str] = []
        counted = list(range(len(files)))
        chosen: dict = {}
        if self.lms:
            chosen, superseded, unknown = pick_newest(self.lms, list(files))
            keep = {str(f) for f in chosen.values()}
            counted = [i for i, f in enumerate(files) if str(f) in keep]
            for f in unknown:
                superseded.append(f"{f.name}: no {self.lms} student id in the file name; "
                                  "not in the gradebook")
        elif self.roster is not None:
            counted, more = newest_per_team(list(files), ds)
            superseded += more
        entries = [{"file": str(f), "sha256": (row or {}).get("sha256", ""), "report": d}
                   for f, row, d in zip(files, rows, ds)]
        pairs = find_pairs(entries, self.roster)
        if self.similar_csv is not None:
            write_similar_csv(self.similar_csv, pairs)
            lines.append(f"{len(pairs)} pair(s) of possible copies"
                         + (": see " + str(self.similar_csv) if pairs else "")
                         + (" (evidence to judge, not a penalty)" if pairs else ""))
        if self.feedback_dir is not None:
            self.feedback_dir.mkdir(parents=True, exist_ok=True)
            skipped = 0
            for f, name, d in zip(files, page_names(list(files)), ds):
                for suffix, render in ((".html", feedback.feedback_html),
                                       (".txt", feedback.feedback_text)):
                    try:
                        text = render(d, self.no_expected)
                    except Exception as e:      # noqa: BLE001 - our bug: this page only
                        self.failed.append(f"{f}: its feedback page could not be written "
                                           f"({type(e).__name__}; a bug in rocketsheet)")
                        text = render(feedback.error_report(
                            str(f), "this page could not be drawn (a bug in rocketsheet, "
                                    "reported to the instructor)"), self.no_expected)
                    skipped += not _write_ours(self.feedback_dir / f"{name}{suffix}", text)
            counted_ds = [ds[i] for i in counted]
            for name, render in (("summary.html", summary.summary_html),
                                 ("summary.txt", summary.summary_text)):
                try:
                    text = render(counted_ds, pairs, superseded)
                except Exception as e:          # noqa: BLE001 - drawn without the charts
                    self.failed.append(f"{name}: {type(e).__name__} (a bug in rocketsheet)")
                    text = render([], pairs, superseded)
                _write_ours(self.feedback_dir / name, text)
            lines.append(f"feedback: {len(files)} page(s) and summary.html in "
                         f"{self.feedback_dir}"
                         + (f"; {skipped} existing file(s) not ours, not overwritten"
                            if skipped else ""))
        if self.lms:
            by_file = {str(f): d for f, d in zip(files, ds)}
            text = (canvas_csv(chosen, by_file, self.lms_column, self.points)
                    if self.lms == "canvas" else moodle_csv(chosen, by_file, self.points))
            out = self.lms_output or Path(f"{self.lms}-grades.csv")
            tmp = out.with_name("." + out.name + ".part")
            tmp.write_text(text, encoding="utf-8")
            tmp.replace(out)
            lines.append(f"{self.lms} gradebook: {len(chosen)} student(s) in {out}"
                         + (f"; {len(superseded)} file(s) not counted (listed in the summary)"
                            if superseded else ""))
            for s in superseded:
                lines.append(f"  not counted: {plain(s)}")
        for s in self.failed:
            lines.append(f"  not written: {plain(s)}")
        return "".join("\n" + x for x in lines)
