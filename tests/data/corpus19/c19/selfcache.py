"""Cached values written by us, for files LibreOffice 7.4 cannot compute or should not re-save.

Excel 365: every formula cell gets the value our evaluator computes, stored as Excel does
(shortest round-trip digits, t="str"/"b"/"e" for text, booleans, errors); dynamic-array
formulas carry cm="1" and point to an xl/metadata.xml part with the XLDAPR property; the
cells a formula spills into hold plain values; strings are shared strings.

Google Sheets: the same, with Google's export habits: numbers written as Java's
Double.toString writes them (1.0, 0.05, 1.0E-4), no docProps, Google-only functions as
IFERROR(__xludf.DUMMYFUNCTION("..."),value) (written so by the file's builder).
"""
import io
import math
import re
import zipfile

from .evaluate import evaluate_deep, Err
from openpyxl.utils import column_index_from_string

METADATA = ('<?xml version="1.0" encoding="UTF-8" standalone="yes"?>\r\n'
            '<metadata xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main" '
            'xmlns:xda="http://schemas.microsoft.com/office/spreadsheetml/2017/dynamicarray">'
            '<metadataTypes count="1"><metadataType name="XLDAPR" minSupportedVersion="120000" copy="1" '
            'pasteAll="1" pasteValues="1" merge="1" splitFirst="1" rowColShift="1" clearFormats="1" '
            'clearComments="1" assign="1" coerce="1" cellMeta="1"/></metadataTypes>'
            '<futureMetadata name="XLDAPR" count="1"><bk><extLst><ext uri="{bdbb8cdc-fa1e-496e-a857-3c3f30c029c3}">'
            '<xda:dynamicArrayProperties fDynamic="1" fCollapsed="0"/></ext></extLst></bk></futureMetadata>'
            '<cellMetadata count="1"><bk><rc t="1" v="0"/></bk></cellMetadata></metadata>')

CT_META = "application/vnd.openxmlformats-officedocument.spreadsheetml.sheetMetadata+xml"
CT_SST = "application/vnd.openxmlformats-officedocument.spreadsheetml.sharedStrings+xml"
REL_META = "http://schemas.openxmlformats.org/officeDocument/2006/relationships/sheetMetadata"
REL_SST = "http://schemas.openxmlformats.org/officeDocument/2006/relationships/sharedStrings"

APP_EXCEL = ('<?xml version="1.0" encoding="UTF-8" standalone="yes"?>\r\n'
             '<Properties xmlns="http://schemas.openxmlformats.org/officeDocument/2006/extended-properties" '
             'xmlns:vt="http://schemas.openxmlformats.org/officeDocument/2006/docPropsVTypes">'
             '<Application>Microsoft Excel</Application><DocSecurity>0</DocSecurity><ScaleCrop>false</ScaleCrop>'
             '<Company></Company><LinksUpToDate>false</LinksUpToDate><SharedDoc>false</SharedDoc>'
             '<HyperlinksChanged>false</HyperlinksChanged><AppVersion>16.0300</AppVersion></Properties>')


def excel_number(x):
    if isinstance(x, bool):
        return "1" if x else "0"
    x = float(x)
    if x == int(x) and abs(x) < 1e15:
        return str(int(x))
    s = repr(x)
    if "e" in s:
        m, e = s.split("e")
        s = f"{m}E{int(e)}"
    return s


def java_number(x):
    """Java's Double.toString, the way Google Sheets writes numbers into .xlsx."""
    x = float(x)
    if x == 0:
        return "0.0"
    a = abs(x)
    if 1e-3 <= a < 1e7:
        s = repr(x)
        if "e" in s:
            s = f"{x:.17f}".rstrip("0")
        if "." not in s:
            s += ".0"
        return s
    m, e = f"{x:.16e}".split("e")
    digits = repr(x)
    # shortest mantissa that round-trips
    for p in range(1, 18):
        cand = f"{x:.{p - 1}e}"
        if float(cand) == x:
            m, e = cand.split("e")
            break
    if "." not in m:
        m += ".0"
    return f"{m}E{int(e)}"


def xml_escape(s):
    return s.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


CELL = re.compile(r'<c ([^>]*?)(?:/>|>(.*?)</c>)', re.S)
ATTR = re.compile(r'(\w+)="([^"]*)"')


def rewrite_sheet(xml, title, vals, number, shared, dynamic):
    def cell(m):
        attrs = dict(ATTR.findall(m.group(1)))
        inner = m.group(2) or ""
        ref = attrs["r"]
        letters = ref.rstrip("0123456789")
        r, c = int(ref[len(letters):]), column_index_from_string(letters)
        fm = re.search(r"<f[^>]*>.*?</f>|<f[^>]*/>", inner, re.S)
        out_attrs = [("r", ref)]
        if "s" in attrs:
            out_attrs.append(("s", attrs["s"]))
        if fm:
            f = fm.group(0)
            v = vals.get((title, r, c))
            if isinstance(v, list):
                v = v[0][0]
            if isinstance(v, Err):
                out_attrs.append(("t", "e"))
                vtext = v.code
            elif isinstance(v, bool):
                out_attrs.append(("t", "b"))
                vtext = "1" if v else "0"
            elif isinstance(v, str):
                out_attrs.append(("t", "str"))
                vtext = xml_escape(v)
            elif v is None:
                vtext = None
            else:
                vtext = number(v)
            if dynamic and 't="array"' in f:
                out_attrs.append(("cm", "1"))
            body = f + (f"<v>{vtext}</v>" if vtext is not None else "")
        elif attrs.get("t") == "inlineStr":
            tm = re.search(r"<t([^>]*)>(.*?)</t>", inner, re.S)
            text = tm.group(2) if tm else ""
            key = (tm.group(1) if tm else "", text)
            if key not in shared["index"]:
                shared["index"][key] = len(shared["list"])
                shared["list"].append(key)
            shared["count"] += 1
            out_attrs.append(("t", "s"))
            body = f"<v>{shared['index'][key]}</v>"
        else:
            vm = re.search(r"<v>(.*?)</v>", inner, re.S)
            t = attrs.get("t")
            if vm is None:
                body = None
            elif t in (None, "n"):
                # openpyxl writes 15 digits; the full value is the one we computed or typed
                v = vals.get((title, r, c))
                if not isinstance(v, (int, float)) or isinstance(v, bool):
                    v = float(vm.group(1))
                body = f"<v>{number(v)}</v>"
            else:
                out_attrs.append(("t", t))
                body = f"<v>{vm.group(1)}</v>"
        a = " ".join(f'{k}="{v}"' for k, v in out_attrs)
        return f"<c {a}/>" if body is None else f"<c {a}>{body}</c>"
    return CELL.sub(cell, xml)


def shared_strings_xml(shared):
    items = "".join(f"<si><t{attr}>{text}</t></si>" for attr, text in shared["list"])
    return ('<?xml version="1.0" encoding="UTF-8" standalone="yes"?>\r\n'
            '<sst xmlns="http://schemas.openxmlformats.org/spreadsheetml/2006/main" '
            f'count="{shared["count"]}" uniqueCount="{len(shared["list"])}">{items}</sst>')


def evaluate_and_fill_spills(wb):
    vals, ev = evaluate_deep(wb)
    for (sheet, r1, c1), (r2, c2) in ev.spills.items():
        ws = wb[sheet]
        for r in range(r1, r2 + 1):
            for c in range(c1, c2 + 1):
                if (r, c) != (r1, c1):
                    v = vals.get((sheet, r, c))
                    ws.cell(row=r, column=c).value = v if not isinstance(v, Err) else None
    return vals


def package(wb, vals, number, dynamic, google):
    buf = io.BytesIO()
    wb.save(buf)
    zin = zipfile.ZipFile(buf)
    names = zin.namelist()
    titles = [ws.title for ws in wb.worksheets]
    shared = {"index": {}, "list": [], "count": 0}
    out = {}
    for name in names:
        data = zin.read(name)
        m = re.match(r"xl/worksheets/sheet(\d+)\.xml$", name)
        if m:
            title = titles[int(m.group(1)) - 1]
            xml = rewrite_sheet(data.decode("utf-8"), title, vals, number, shared, dynamic)
            if google:
                xml = xml.replace("<calcPr", "<calcPr") 
                xml = re.sub(r"<sheetFormatPr [^>]*/>",
                             '<sheetFormatPr customHeight="1" defaultColWidth="12.63" defaultRowHeight="15.75"/>', xml)
                xml = re.sub(r"<outlinePr [^>]*/>", '<outlinePr summaryBelow="0" summaryRight="0"/>', xml)
            data = xml.encode("utf-8")
        out[name] = data
    out["xl/sharedStrings.xml"] = shared_strings_xml(shared).encode("utf-8")
    ct = out["[Content_Types].xml"].decode("utf-8")
    adds = f'<Override PartName="/xl/sharedStrings.xml" ContentType="{CT_SST}"/>'
    rels = out["xl/_rels/workbook.xml.rels"].decode("utf-8")
    radds = f'<Relationship Id="rId90" Type="{REL_SST}" Target="sharedStrings.xml"/>'
    if dynamic:
        out["xl/metadata.xml"] = METADATA.encode("utf-8")
        adds += f'<Override PartName="/xl/metadata.xml" ContentType="{CT_META}"/>'
        radds += f'<Relationship Id="rId91" Type="{REL_META}" Target="metadata.xml"/>'
    ct = ct.replace("</Types>", adds + "</Types>")
    rels = rels.replace("</Relationships>", radds + "</Relationships>")
    if google:
        for n in ("docProps/app.xml", "docProps/core.xml"):
            out.pop(n, None)
        ct = re.sub(r'<Override PartName="/docProps/[^"]*"[^>]*/>', "", ct)
        r0 = out["_rels/.rels"].decode("utf-8")
        r0 = re.sub(r'<Relationship [^>]*Target="/?docProps/[^"]*"[^>]*/>', "", r0)
        out["_rels/.rels"] = r0.encode("utf-8")
    else:
        out["docProps/app.xml"] = APP_EXCEL.encode("utf-8")
    if google:
        wbx = out["xl/workbook.xml"].decode("utf-8")
        wbx = re.sub(r"<calcPr [^>]*/>", "<calcPr/>", wbx)
        out["xl/workbook.xml"] = wbx.encode("utf-8")
    out["[Content_Types].xml"] = ct.encode("utf-8")
    out["xl/_rels/workbook.xml.rels"] = rels.encode("utf-8")
    return out


def write_zip(members, dst):
    order = ["[Content_Types].xml", "_rels/.rels"] + sorted(k for k in members if k not in
                                                            ("[Content_Types].xml", "_rels/.rels"))
    with zipfile.ZipFile(dst, "w", zipfile.ZIP_DEFLATED) as z:
        for name in order:
            info = zipfile.ZipInfo(name, (2016, 2, 1, 10, 0, 0))
            info.compress_type = zipfile.ZIP_DEFLATED
            z.writestr(info, members[name])


def write_excel365(spec, dst):
    from .finish import autofit
    wb = spec.bk.wb
    autofit(wb)
    wb.calculation.calcId = 191029
    wb.calculation.fullCalcOnLoad = False
    wb.properties.creator = "Team 5"
    wb.properties.lastModifiedBy = "Team 5"
    vals = evaluate_and_fill_spills(wb)
    write_zip(package(wb, vals, excel_number, dynamic=True, google=False), dst)


def write_google(spec, dst):
    from .finish import autofit
    wb = spec.bk.wb
    autofit(wb)
    wb.calculation.calcId = 0
    wb.calculation.fullCalcOnLoad = False
    vals = evaluate_and_fill_spills(wb)
    write_zip(package(wb, vals, java_number, dynamic=False, google=True), dst)
