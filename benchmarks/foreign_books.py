"""`rocketsheet calc` on workbooks it did not write: the test books of pycel, xlcalculator and
formulas, against the values Excel or LibreOffice cached in them.

    python benchmarks/foreign_books.py CACHE [--books DIR ...] [--rocketsheet PATH]
        [--timeout S] [--memory-mb M] [--jobs N] [--only TEXT] [--json OUT.json]

Downloads the sdists named in SOURCES into CACHE/sdists with pip (once: a file already there is
reused), extracts every .xlsx/.xlsm/.ods they hold into CACHE/books (one copy of each distinct
content, under the newest release that ships it), adds the books of each --books folder (no
pycel sdist ships its test books: pass a checkout's tests/fixtures), and runs
`rocketsheet calc --json BOOK` on each in a subprocess with a time and an address-space limit.

Only books saved by Excel or LibreOffice (docProps/app.xml's Application and AppVersion,
meta.xml's generator for .ods) are compared: a book written by a library (openpyxl, ...) holds
no value a spreadsheet computed; those are listed apart. The cached values are read here, not
by rocketsheet's reader. Each formula cell's value is compared with its cached value: numbers
within a relative 1e-9 and an absolute 1e-12, text exactly (ECMA-376 _xHHHH_ escapes decoded),
booleans as booleans (LibreOffice, which has no boolean type, stores TRUE as the number 1: a
boolean equal to that number counts as equal, and is counted), errors by their text, an empty
text as the file stores it (t="str" with an empty <v>). A cell with no cached value is counted
apart and not compared; a cell of a refused book counts as a formula cell not output.

Prints, per book and in total: exit code, traceback or not, the `Error:` line of a refused book,
formula cells, cells compared and equal; the differing cells grouped by the first function of
the formula and the kind of difference; and, for formulas' test.xlsx, the share of equal cells
among those that use only the functions the README's "Evaluation engines" section lists.
--json writes every record, each differing cell included.
"""

from __future__ import annotations

import argparse
import collections
import concurrent.futures
import datetime
import hashlib
import json
import math
import re
import shutil
import subprocess
import sys
import tarfile
import zipfile
from dataclasses import dataclass, field
from pathlib import Path, PurePosixPath

from defusedxml import ElementTree

#: (package, releases), newest first: the fewest releases whose sdists together hold every
#: distinct test book that any release ever shipped (xlcalculator's are in 0.1.0-0.5.0,
#: formulas' in 0.0.1-0.2.0 and 1.1.1-1.2.3; none of pycel's 25 sdists holds one, the one named
#: shows it).
SOURCES = (
    ("xlcalculator", ("0.5.0", "0.4.0", "0.2.9", "0.1.0")),
    ("formulas", ("1.2.3", "1.2.2", "1.1.1", "0.2.0", "0.1.1", "0.0.2")),
    ("pycel", ("1.0b30",)),
)
BOOK_SUFFIXES = (".xlsx", ".xlsm", ".ods")
EXCEL = re.compile(r"Microsoft (Macintosh )?Excel \d+\.\d{4}")
REL_TOL, ABS_TOL = 1e-9, 1e-12
NS = {"m": "http://schemas.openxmlformats.org/spreadsheetml/2006/main",
      "r": "http://schemas.openxmlformats.org/officeDocument/2006/relationships",
      "pr": "http://schemas.openxmlformats.org/package/2006/relationships",
      "office": "urn:oasis:names:tc:opendocument:xmlns:office:1.0",
      "table": "urn:oasis:names:tc:opendocument:xmlns:table:1.0",
      "text": "urn:oasis:names:tc:opendocument:xmlns:text:1.0",
      "calcext": "urn:org:documentfoundation:names:experimental:calc:xmlns:calcext:1.0"}
ERROR_CODES = ("#NULL!", "#DIV/0!", "#VALUE!", "#REF!", "#NAME?", "#NUM!", "#N/A")
_FUNC = re.compile(r"(?<![\w.])((?:_xlfn\.|_xlws\.)?[A-Z][A-Z0-9.]*)\s*\(", re.I)
_STRING = re.compile(r'"(?:[^"]|"")*"')


@dataclass(frozen=True)
class Error:
    """A cached error value, e.g. #N/A."""
    code: str


MISSING = object()   #: a formula cell with no cached value


@dataclass
class Book:
    path: Path
    source: str            #: "sdist", or the --books folder it came from
    origins: list          #: "package release: path" of every copy of this content
    application: str
    cells: dict = field(default_factory=dict)   #: "Sheet!A1" -> (formula, cached value)
    unreadable: str = ""   #: why the cached values could not be read here

    @property
    def trusted(self) -> bool:
        """Saved by Excel (its Application and a version such as 16.0300; openpyxl writes
        "Microsoft Excel Compatible / Openpyxl 3.1.5", version 3.1) or by LibreOffice."""
        return bool(EXCEL.fullmatch(self.application)) or self.application.startswith(
            "LibreOffice")

    @property
    def libreoffice(self) -> bool:
        return self.application.startswith("LibreOffice")


# ------------------------------------------------------------------------------------------
# Collecting the books.


def download(cache: Path, pip: list[str]) -> list[tuple[str, str, Path]]:
    """(package, release, sdist) of every release in SOURCES; pip runs only for a missing one."""
    folder = cache / "sdists"
    folder.mkdir(parents=True, exist_ok=True)
    out = []
    for package, releases in SOURCES:
        for release in releases:
            found = sorted(folder.glob(f"{package}-{release}.tar.gz"))
            if not found:
                subprocess.run(pip + ["download", "--quiet", "--no-deps", "--no-binary", ":all:",
                                      f"{package}=={release}", "-d", str(folder)], check=True)
                found = sorted(folder.glob(f"{package}-{release}.tar.gz"))
            out.append((package, release, found[0]))
    return out


def _is_book(name: str) -> bool:
    base = PurePosixPath(name).name
    return base.lower().endswith(BOOK_SUFFIXES) and not base.startswith("~$")


def collect(cache: Path, sdists, extra_dirs) -> tuple[list[Book], list[str]]:
    """(one Book per distinct content, extracted under CACHE/books; the sdists with no book)."""
    books: dict[str, Book] = {}
    empty = []

    def add(data: bytes, label: str, rel: str, source: str):
        digest = hashlib.sha256(data).hexdigest()
        origin = f"{label}: {rel}"
        if digest in books:
            books[digest].origins.append(origin)
            return
        dest = cache / "books" / label / rel
        dest.parent.mkdir(parents=True, exist_ok=True)
        dest.write_bytes(data)
        books[digest] = Book(dest, source, [origin], application(dest))

    for package, release, sdist in sdists:
        with tarfile.open(sdist) as tar:
            members = [m for m in tar.getmembers() if m.isfile() and _is_book(m.name)]
            for m in sorted(members, key=lambda m: m.name):
                rel = m.name.split("/", 1)[-1]
                add(tar.extractfile(m).read(), f"{package}-{release}", rel, "sdist")
        if not members:
            empty.append(sdist.name)
    for folder in map(Path, extra_dirs):
        for p in sorted(folder.rglob("*")):
            if p.is_file() and _is_book(p.name):
                add(p.read_bytes(), folder.name, p.relative_to(folder).as_posix(), folder.name)
    return list(books.values()), empty


def application(path: Path) -> str:
    """The program that saved the file, as the file says (or why it cannot be told)."""
    try:
        with zipfile.ZipFile(path) as z:
            names = set(z.namelist())
            if "docProps/app.xml" in names:
                root = ElementTree.fromstring(z.read("docProps/app.xml"))
                found = {el.tag.rsplit("}", 1)[-1]: (el.text or "").strip() for el in root}
                text = f"{found.get('Application', '')} {found.get('AppVersion', '')}".strip()
                return text or "(empty docProps/app.xml)"
            if "meta.xml" in names:
                m = re.search(rb"<meta:generator>([^<]*)</meta:generator>", z.read("meta.xml"))
                return m.group(1).decode() if m else "(no generator in meta.xml)"
            return "(no docProps/app.xml)"
    except (zipfile.BadZipFile, OSError, ElementTree.ParseError) as e:
        return f"(unreadable: {type(e).__name__})"


# ------------------------------------------------------------------------------------------
# The cached values, read here, independently of rocketsheet's reader.


def _part(folder: str, target: str) -> str:
    if target.startswith("/"):
        return target.lstrip("/")
    stack: list[str] = []
    for piece in (folder.split("/") if folder else []) + target.split("/"):
        if piece == "..":
            if stack:
                stack.pop()
        elif piece not in ("", "."):
            stack.append(piece)
    return "/".join(stack)


def _rels(z: zipfile.ZipFile, part: str) -> dict[str, str]:
    folder, _, base = part.rpartition("/")
    name = f"{folder}/_rels/{base}.rels" if folder else f"_rels/{base}.rels"
    if name not in z.namelist():
        return {}
    root = ElementTree.fromstring(z.read(name))
    return {r.get("Id"): _part(folder, r.get("Target", ""))
            for r in root.findall("pr:Relationship", NS) if r.get("TargetMode") != "External"}


_ESCAPED = re.compile(r"_x([0-9A-Fa-f]{4})_")


def unescape(text: str) -> str:
    """ECMA-376 Part 1, 22.9.2.19 (ST_Xstring): "_xHHHH_" is the character U+HHHH (Excel
    writes control characters so, and a literal "_x" as "_x005F_x")."""
    return _ESCAPED.sub(lambda m: chr(int(m.group(1), 16)), text) if "_x" in text else text


def _string(el) -> str:
    """A shared or inline string: its <t> runs, phonetic runs left out."""
    if el is None:
        return ""
    t = el.find("m:t", NS)
    if t is not None:
        return unescape(t.text or "")
    return unescape("".join(r.findtext("m:t", "", NS) for r in el.findall("m:r", NS)))


def xlsx_cells(path: Path) -> dict:
    """"Sheet!A1" -> (formula text, cached value) of every formula cell of an xlsx/xlsm; an
    array formula's text is shown in braces."""
    from openpyxl.formula.translate import Translator
    out: dict = {}
    with zipfile.ZipFile(path) as z:
        names = set(z.namelist())
        wb_part = next((t for t in _rels(z, "").values() if t.endswith("workbook.xml")),
                       "xl/workbook.xml")
        rels = _rels(z, wb_part)
        sst = next((t for t in rels.values() if t.endswith("sharedStrings.xml")), None)
        strings = [_string(si) for si in ElementTree.fromstring(z.read(sst)).findall("m:si", NS)
                   ] if sst in names else []
        for sheet in ElementTree.fromstring(z.read(wb_part)).iterfind("m:sheets/m:sheet", NS):
            part = rels.get(sheet.get(f"{{{NS['r']}}}id"))
            if part not in names:
                continue
            title, masters = sheet.get("name"), {}
            for c in ElementTree.fromstring(z.read(part)).iterfind("m:sheetData/m:row/m:c", NS):
                f = c.find("m:f", NS)
                if f is None:
                    continue
                ref, text = c.get("r"), f.text or ""
                if f.get("t") == "shared":
                    if text:
                        masters[f.get("si")] = (text, ref)
                    elif f.get("si") in masters:
                        mtext, mref = masters[f.get("si")]
                        text = Translator("=" + mtext, mref).translate_formula(ref)[1:]
                if text.strip():
                    shown = "{=" + text + "}" if f.get("t") == "array" else text
                    out[f"{title}!{ref}"] = (shown, _xlsx_value(c, strings))
    return out


def _xlsx_value(c, strings):
    kind, v = c.get("t", "n"), c.find("m:v", NS)
    if kind == "inlineStr":
        return _string(c.find("m:is", NS))
    if v is None:
        return MISSING
    text = v.text or ""
    if kind == "s":
        return strings[int(text)]
    if kind == "str":
        return unescape(text)
    if kind == "b":
        return text.strip() in ("1", "true")
    if kind == "e":
        return Error(text.strip())
    if not text.strip():
        return MISSING
    return float(text) if kind == "n" else text


def _column(n: int) -> str:
    s = ""
    while n:
        n, r = divmod(n - 1, 26)
        s = chr(65 + r) + s
    return s


def ods_cells(path: Path) -> dict:
    """The same for an OpenDocument spreadsheet (content.xml)."""
    q = {k: f"{{{NS[k]}}}" for k in ("office", "table", "text", "calcext")}
    out: dict = {}
    with zipfile.ZipFile(path) as z:
        root = ElementTree.fromstring(z.read("content.xml"))
    for table in root.iter(q["table"] + "table"):
        title, row = table.get(q["table"] + "name"), 0
        for tr in table.iter(q["table"] + "table-row"):
            row += 1
            col = 0
            for cell in tr:
                if cell.tag not in (q["table"] + "table-cell", q["table"] + "covered-table-cell"):
                    continue
                col += 1
                formula = cell.get(q["table"] + "formula")
                if formula:
                    out[f"{title}!{_column(col)}{row}"] = (formula, _ods_value(cell, q))
                col += int(cell.get(q["table"] + "number-columns-repeated", "1")) - 1
            row += int(tr.get(q["table"] + "number-rows-repeated", "1")) - 1
    return out


def _ods_value(cell, q):
    kind = cell.get(q["calcext"] + "value-type") or cell.get(q["office"] + "value-type")
    shown = "\n".join("".join(p.itertext()) for p in cell.findall(q["text"] + "p"))
    if kind == "error":
        return Error(shown)
    if kind == "boolean":
        return cell.get(q["office"] + "boolean-value") == "true"
    if kind in ("float", "percentage", "currency"):
        return float(cell.get(q["office"] + "value"))
    if kind == "date":
        d = datetime.datetime.fromisoformat(cell.get(q["office"] + "date-value"))
        return (d - datetime.datetime(1899, 12, 30)).total_seconds() / 86400
    if kind == "string":
        return cell.get(q["office"] + "string-value") or shown
    return MISSING


def read_cached(book: Book) -> None:
    try:
        book.cells = (ods_cells if book.path.suffix.lower() == ".ods" else xlsx_cells)(book.path)
    except Exception as e:       # a book this reader cannot read is reported, not fatal
        book.unreadable = f"{type(e).__name__}: {e}"


# ------------------------------------------------------------------------------------------
# Running calc and comparing.


def run_calc(tool: list[str], book: Path, timeout_s: float, memory_mb: int) -> dict:
    def limit():
        import resource
        size = memory_mb * 1024 * 1024
        resource.setrlimit(resource.RLIMIT_AS, (size, size))
    try:
        # calc's own limit a little under the harness's, so a slow book is calc's "timed out"
        p = subprocess.run(tool + ["calc", "--json", "--timeout", f"{max(timeout_s - 10, 1):g}",
                                   str(book)], capture_output=True, text=True,
                           timeout=timeout_s, preexec_fn=limit, stdin=subprocess.DEVNULL)
    except subprocess.TimeoutExpired:
        return {"rc": None, "timed_out": True, "stderr": "", "values": None}
    try:
        values = json.loads(p.stdout) if p.stdout.strip() else None
    except json.JSONDecodeError:
        values = None
    return {"rc": p.returncode, "timed_out": False, "stderr": p.stderr, "values": values}


def same(cached, ours, libreoffice: bool) -> str | None:
    """"equal", "lo-boolean" (a boolean for LibreOffice's 1 or 0), or None."""
    if isinstance(cached, bool):
        return "equal" if isinstance(ours, bool) and ours == cached else None
    if isinstance(cached, float):
        if isinstance(ours, bool):
            return "lo-boolean" if libreoffice and float(ours) == cached else None
        if isinstance(ours, (int, float)) and math.isclose(ours, cached, rel_tol=REL_TOL,
                                                           abs_tol=ABS_TOL):
            return "equal"
        return None
    if isinstance(cached, Error):
        return "equal" if ours == cached.code else None
    return "equal" if isinstance(ours, str) and ours == cached else None


def kind(v) -> str:
    if v is MISSING:
        return "no value"
    if v is None:
        return "blank"
    if isinstance(v, bool):
        return "boolean"
    if isinstance(v, (int, float)):
        return "number"
    if isinstance(v, Error):
        return v.code
    if v in ERROR_CODES:
        return v
    return "empty text" if v == "" else "text"


def functions(formula: str) -> list[str]:
    """The functions a formula calls, in order, _xlfn./_xlws. prefixes dropped."""
    bare = _STRING.sub('""', formula)
    return [re.sub(r"^_xl(fn|ws)\.", "", f, flags=re.I).upper() for f in _FUNC.findall(bare)]


def covered_functions(readme: Path) -> set[str]:
    """The fast engine's functions, as the README's "Evaluation engines" section lists them."""
    section = readme.read_text(encoding="utf-8").split("## Evaluation engines", 1)[-1]
    bullet = section.split("\n## ", 1)[0].split("covers the operators", 1)[-1].split("\n* ")[0]
    spans = re.findall(r"`([^`]*)`", bullet)      # the longest code span is the list
    return set(max(spans, key=len).split()) if spans else set()


def compare(book: Book, result: dict, covered: set[str]) -> dict:
    ours = result["values"] or {}
    err = result["stderr"]
    lines = [x for x in err.splitlines() if x.strip()]
    rec = {"book": str(book.path), "source": book.source, "origins": book.origins,
           "application": book.application, "rc": result["rc"],
           "timed_out": result["timed_out"],
           "traceback": "Traceback (most recent call last)" in err,
           "error": next((x for x in lines if x.startswith("Error:")), None),
           "last_stderr_line": lines[-1] if lines else "",
           "notes": [x for x in lines if x.startswith("note:")],
           "unreadable_here": book.unreadable,
           "cells": len(book.cells), "compared": 0, "equal": 0, "lo_boolean": 0,
           "no_cached": 0, "not_output": 0, "covered_cells": 0, "covered_arrays": 0,
           "covered_compared": 0, "covered_equal": 0, "diffs": []}
    for key, (formula, cached) in book.cells.items():
        names = functions(formula)
        fast = set(names) <= covered
        rec["covered_cells"] += fast
        rec["covered_arrays"] += fast and formula.startswith("{")
        if cached is MISSING:
            rec["no_cached"] += 1
            continue
        if key not in ours:
            rec["not_output"] += 1
            continue
        rec["compared"] += 1
        rec["covered_compared"] += fast
        verdict = same(cached, ours[key], book.libreoffice)
        if verdict:
            rec["equal"] += 1
            rec["covered_equal"] += fast
            rec["lo_boolean"] += verdict == "lo-boolean"
            continue
        rec["diffs"].append({"cell": key, "formula": formula, "ours": ours[key],
                             "cached": cached.code if isinstance(cached, Error) else cached,
                             "function": names[0] if names else "(operators)",
                             "kinds": f"{kind(ours[key])} for {kind(cached)}",
                             "covered": fast})
    return rec


COUNTS = ("cells", "compared", "equal", "lo_boolean", "no_cached", "not_output")


def totals(records: list[dict]) -> dict:
    t: collections.Counter = collections.Counter()
    for r in records:
        t["books"] += 1
        for k in COUNTS:
            t[k] += r[k]
        t["tracebacks"] += r["traceback"]
        t["timed out"] += r["timed_out"]
        t[f"exit {r['rc']}"] += 1
    return dict(t)


def _share(a: int, b: int) -> str:
    return f"{100 * a / b:.2f} %" if b else "-"


def report(books, untrusted, empty, records, cache: Path, out) -> None:
    p = lambda *a: print(*a, file=out)          # noqa: E731
    p("# rocketsheet calc on foreign test books\n")
    p(f"{len(books)} books, {len(books) - len(untrusted)} saved by Excel or LibreOffice.")
    if empty:
        p(f"Sdists with no test book: {', '.join(empty)}.")
    p("\n## Books not saved by a spreadsheet (not compared)\n")
    for b in untrusted:
        p(f"- {b.path.relative_to(cache)} ({b.application}): {'; '.join(b.origins)}")
    if not untrusted:
        p("- none")
    p("\n## Per book\n")
    p("| book | application | exit | traceback | formula cells | compared | equal | "
      "no cached value | not output | Error line |")
    p("|---|---|---|---|---|---|---|---|---|---|")
    for r in records:
        name = Path(r["book"]).relative_to(cache / "books")
        p(f"| {name} | {r['application']} | {'timeout' if r['timed_out'] else r['rc']} | "
          f"{'yes' if r['traceback'] else ''} | {r['cells']} | {r['compared']} | {r['equal']} "
          f"| {r['no_cached']} | {r['not_output']} | {r['error'] or r['unreadable_here']} |")
    p("\n## Totals\n")
    for label, recs in [("all", records)] + sorted(
            collections.OrderedDict((r["source"], [x for x in records if x["source"] ==
                                                   r["source"]]) for r in records).items()):
        t = totals(recs)
        p(f"- {label}: {json.dumps(t)}; equal / formula cells {_share(t['equal'], t['cells'])}"
          f", equal / compared {_share(t['equal'], t['compared'])}")
    groups = collections.defaultdict(list)
    for r in records:
        for d in r["diffs"]:
            groups[(d["function"], d["kinds"])].append((Path(r["book"]).name, d))
    p("\n## Differing cells by first function and kind\n")
    p("| function | ours for cached | cells | example | formula | ours | cached |")
    p("|---|---|---|---|---|---|---|")
    for (fn, kinds), items in sorted(groups.items(), key=lambda kv: (-len(kv[1]), kv[0])):
        name, d = items[0]
        p(f"| {fn} | {kinds} | {len(items)} | {name}!{d['cell']} | "
          f"`{d['formula'].replace('|', '&#124;')}` | {d['ours']!r} | {d['cached']!r} |")
    p("\n## formulas' test.xlsx: cells that use only covered functions\n")
    for r in records:
        if Path(r["book"]).name == "test.xlsx" and "formulas" in r["book"]:
            p(f"- {Path(r['book']).relative_to(cache / 'books')}: {r['covered_cells']} cells "
              f"use only covered functions ({r['covered_arrays']} of them array formulas), "
              f"{r['covered_compared']} compared, {r['covered_equal']} equal "
              f"({_share(r['covered_equal'], r['covered_cells'])} of them, "
              f"{_share(r['covered_equal'], r['covered_compared'])} of those compared); "
              f"exit {r['rc']}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("cache", type=Path, help="folder for the sdists and the extracted books")
    ap.add_argument("--books", action="append", default=[], metavar="DIR",
                    help="a folder of more books (e.g. pycel's tests/fixtures); repeatable")
    ap.add_argument("--rocketsheet", default=shutil.which("rocketsheet") or "rocketsheet",
                    help="the rocketsheet command (may include arguments before 'calc')")
    ap.add_argument("--pip", default=f"{sys.executable} -m pip",
                    help="the pip command that downloads the sdists")
    ap.add_argument("--readme", type=Path,
                    default=Path(__file__).resolve().parent.parent / "README.md",
                    help="the README whose Evaluation engines section lists the covered functions")
    ap.add_argument("--timeout", type=float, default=300, help="seconds per book")
    ap.add_argument("--memory-mb", type=int, default=4096, help="address space per book")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", default=None, help="only books whose path contains this text")
    ap.add_argument("--json", type=Path, default=None, help="write every record here")
    args = ap.parse_args()

    books, empty = collect(args.cache, download(args.cache, args.pip.split()), args.books)
    if args.only:
        books = [b for b in books if args.only in str(b.path)]
    trusted = [b for b in books if b.trusted]
    untrusted = [b for b in books if not b.trusted]
    for b in trusted:
        read_cached(b)
    covered = covered_functions(args.readme) if args.readme.exists() else set()
    tool = args.rocketsheet.split()
    with concurrent.futures.ThreadPoolExecutor(args.jobs) as pool:
        results = list(pool.map(lambda b: run_calc(tool, b.path, args.timeout, args.memory_mb),
                                trusted))
    records = [compare(b, res, covered) for b, res in zip(trusted, results)]
    report(books, untrusted, empty, records, args.cache, sys.stdout)
    if args.json:
        args.json.write_text(json.dumps({"totals": totals(records), "books": records},
                                        indent=1, default=str), encoding="utf-8")


if __name__ == "__main__":
    main()
