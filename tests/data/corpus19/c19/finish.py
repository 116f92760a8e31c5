"""From openpyxl books to finished files: LibreOffice re-save, own caching, normalisation."""
import datetime
import os
import re
import shutil
import subprocess
import zipfile

FIXED = datetime.datetime(2016, 2, 1, 10, 0, 0)
ZIP_TIME = (2016, 2, 1, 10, 0, 0)

XCU = """<?xml version="1.0" encoding="UTF-8"?>
<oor:items xmlns:oor="http://openoffice.org/2001/registry" xmlns:xs="http://www.w3.org/2001/XMLSchema" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="OOXMLRecalcMode" oor:op="fuse"><value>0</value></prop></item>
<item oor:path="/org.openoffice.Office.Calc/Formula/Load"><prop oor:name="ODFRecalcMode" oor:op="fuse"><value>0</value></prop></item>
</oor:items>
"""


def soffice(files, fmt, outdir, profile):
    """Convert files with one LibreOffice run (its own profile, so parallel users don't clash)."""
    if not files:
        return
    # LibreOffice's default load setting: cells without a cached value are calculated.
    # (Forcing "always recalculate" on load made LibreOffice 7.4 give #VALUE! in a whole
    # column of one correct table, so it is not used.)
    os.makedirs(outdir, exist_ok=True)
    cmd = ["soffice", f"-env:UserInstallation=file://{profile}", "--headless", "--norestore",
           "--convert-to", fmt, "--outdir", outdir] + list(files)
    res = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    for f in files:
        base = os.path.splitext(os.path.basename(f))[0]
        ext = fmt.split(":")[0]
        if not os.path.exists(os.path.join(outdir, base + "." + ext)):
            raise RuntimeError(f"LibreOffice did not convert {f}: {res.stdout} {res.stderr}")


def autofit(wb):
    """Column widths as a team's double-click on the column border leaves them."""
    from openpyxl.utils import get_column_letter
    for ws in wb.worksheets:
        widths = {}
        for row in ws.iter_rows():
            for c in row:
                v = c.value
                if v is None:
                    continue
                if isinstance(v, str) and not v.startswith("="):
                    n = len(v)
                    if n > 40:      # titles and notes run over the next cells
                        continue
                else:
                    n = 9
                widths[c.column] = max(widths.get(c.column, 0), n)
        for ci, n in widths.items():
            letter = get_column_letter(ci)
            if ws.column_dimensions[letter].hidden:
                continue
            ws.column_dimensions[letter].width = round(min(max(8.5, n * 1.1 + 1), 46), 1)


def save_book(bk, path):
    autofit(bk.wb)
    bk.wb.properties.creator = "ENGN 110 team"
    bk.wb.properties.lastModifiedBy = "ENGN 110 team"
    bk.wb.properties.created = FIXED
    bk.wb.properties.modified = FIXED
    bk.wb.calculation.fullCalcOnLoad = True
    bk.wb.save(path)


def normalize_zip(path, replace=None):
    """Fixed entry times and document dates; optional {member: fn(bytes)->bytes} edits."""
    replace = replace or {}
    tmp = path + ".tmp"
    with zipfile.ZipFile(path) as zin, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zout:
        names = zin.namelist()
        # mimetype first and stored, as ODF requires
        order = (["mimetype"] if "mimetype" in names else []) + [n for n in names if n != "mimetype"]
        for name in order:
            data = zin.read(name)
            if name in replace:
                data = replace[name](data)
            data = stable(name, data)
            if name in ("docProps/core.xml", "meta.xml"):
                data = re.sub(rb"(<dcterms:created[^>]*>)[^<]*", rb"\g<1>2016-02-01T10:00:00Z", data)
                data = re.sub(rb"(<dcterms:modified[^>]*>)[^<]*", rb"\g<1>2016-02-01T10:00:00Z", data)
                data = re.sub(rb"(<meta:creation-date>)[^<]*", rb"\g<1>2016-02-01T10:00:00", data)
                data = re.sub(rb"(<dc:date>)[^<]*", rb"\g<1>2016-02-01T10:00:00", data)
                data = re.sub(rb"(<meta:editing-duration>)[^<]*", rb"\g<1>PT0S", data)
            info = zipfile.ZipInfo(name, ZIP_TIME)
            info.compress_type = zipfile.ZIP_STORED if name == "mimetype" else zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zout.writestr(info, data)
        for extra in replace.get("__add__", {}).items() if "__add__" in replace else []:
            pass
    os.replace(tmp, path)


def stable(name, data):
    """Undo what LibreOffice makes differ from run to run: random chart axis ids and the
    hash order of the .ods master page styles."""
    if re.match(r"xl/charts/chart\d+\.xml$", name):
        ids = {}

        def axis(m):
            new_id = ids.setdefault(m.group(2), str(100001 + len(ids)).encode())
            return m.group(1) + new_id + m.group(3)
        data = re.sub(rb'(<c:(?:axId|crossAx) val=")(\d+)(")', axis, data)
    if name == "styles.xml":
        m = re.search(rb"(<office:master-styles>)(.*?)(</office:master-styles>)", data, re.S)
        if m:
            pages = re.findall(rb"<style:master-page .*?</style:master-page>", m.group(2), re.S)
            if b"".join(pages) == m.group(2):
                data = data[:m.start(2)] + b"".join(sorted(pages)) + data[m.end(2):]
    return data


def add_members(path, members):
    """Add new zip members {name: bytes}."""
    tmp = path + ".tmp"
    with zipfile.ZipFile(path) as zin, zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as zout:
        for item in zin.infolist():
            zout.writestr(item, zin.read(item.filename))
        for name, data in members.items():
            info = zipfile.ZipInfo(name, ZIP_TIME)
            info.compress_type = zipfile.ZIP_DEFLATED
            info.external_attr = 0o644 << 16
            zout.writestr(info, data)
    os.replace(tmp, path)


def finish_all(specs, work, outdir):
    stage = os.path.join(work, "stage")
    os.makedirs(stage)
    profile = os.path.join(work, "profile")
    groups = {"xlsx": [], "ods": []}
    later = []
    for s in specs:
        base, ext = os.path.splitext(s.name)
        staged = os.path.join(stage, base + ".xlsx")
        if s.finish in ("lo", "ods"):
            save_book(s.bk, staged)
            groups["xlsx" if s.finish == "lo" else "ods"].append(staged)
        else:
            later.append((s, staged))
    lo_out = os.path.join(work, "lo")
    soffice(groups["xlsx"], "xlsx:Calc MS Excel 2007 XML", lo_out, profile)
    soffice(groups["ods"], "ods", lo_out, profile)
    for s in specs:
        if s.finish not in ("lo", "ods"):
            continue
        src = os.path.join(lo_out, s.name)
        dst = os.path.join(outdir, s.name)
        shutil.copyfile(src, dst)
        if s.post:
            s.post(dst, work, profile)
        normalize_zip(dst)
    from . import selfcache
    for s, staged in later:
        dst = os.path.join(outdir, s.name)
        if s.finish == "excel365":
            selfcache.write_excel365(s, dst)
        elif s.finish == "google":
            selfcache.write_google(s, dst)
        else:
            raise ValueError(s.finish)
        normalize_zip(dst)


def manifest_entry(s):
    e = dict(file=s.name, correct=s.correct, cheat=s.cheat, shapes=s.shapes, variant=s.variant,
             inputs=s.bk.inputs, expected=s.expected, result_cells=s.bk.results)
    if not s.correct:
        m = dict(s.mistake)
        m["file_gives"] = s.gives_view
        e["mistake"] = m
    e["options"] = s.options
    e["written_by"] = {"lo": "LibreOffice 7.4 re-save (.xlsx)", "ods": "LibreOffice 7.4 re-save (.ods)",
                       "excel365": "own writer: Excel 365 storage, cached values from c19/evaluate.py",
                       "google": "own writer: Google Sheets export style, cached values from c19/evaluate.py"
                       }[s.finish]
    notes = [s.notes] if s.notes else []
    notes += [n for n in s.bk.notes if n not in notes]
    e["notes"] = " ".join(notes)
    return e
