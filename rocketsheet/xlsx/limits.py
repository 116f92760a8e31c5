"""Safety limits checked before any XML is parsed: file size, zip entries, sizes, ratios.

Every file is untrusted. Before anything parses it, the zip's central directory is checked
(entry count, total uncompressed size, each entry's compression ratio), and the path must be a
regular file (a FIFO, a device or a directory is refused without being opened).
"""

from __future__ import annotations

import os
import stat
import zipfile
from pathlib import Path

from ..engine.values import MAX_CELLS
from ..errors import UnreadableWorkbook

#: Limits, generous for real coursework (a dt = 0.001 key is about 4 MB unpacked).
MAX_FILE_BYTES = 50 * 1024 * 1024
MAX_ZIP_ENTRIES = 2_000
MAX_UNCOMPRESSED_BYTES = 300 * 1024 * 1024
MAX_COMPRESSION_RATIO = 200          # per entry, for entries over 1 MB uncompressed

OLE_MAGIC = b"\xd0\xcf\x11\xe0\xa1\xb1\x1a\xe1"   # legacy .xls, and encrypted OOXML


def sniff(path: Path, head: bytes) -> str | None:
    """What a file that is not an OOXML zip is, for the error message."""
    if not head:
        return "an empty file"
    if head.startswith(OLE_MAGIC):
        return "ole"
    if head.startswith(b"%PDF"):
        return "a PDF document"
    if head[:5].lower() in (b"<?xml", b"<html") or head[:9].lower() == b"<!doctype":
        return "an XML or HTML file"
    try:
        text = head.decode("utf-8")
        if "," in text or ";" in text or "\t" in text:
            return "a text (CSV) file"
        return "a text file"
    except UnicodeDecodeError:
        return None


def file_kind(mode: int) -> str:
    """What a non-regular file is, in words ("a FIFO (named pipe)"), from its st_mode."""
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO (named pipe)"
    if stat.S_ISSOCK(mode):
        return "a socket"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISLNK(mode):
        return "a symbolic link"
    return "not a regular file"


def _check_path(path: Path) -> None:
    """A regular file of at most MAX_FILE_BYTES; decided from stat alone (nothing is opened,
    so a FIFO cannot block us)."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise UnreadableWorkbook(f"{path}: no such file") from None
    except OSError as e:
        raise UnreadableWorkbook(f"{path}: cannot be read ({e.strerror})") from None
    if stat.S_ISDIR(st.st_mode):
        raise UnreadableWorkbook(f"{path} is a directory; give a .xlsx file (use "
                                 "`rocketsheet grade` for a folder)")
    if not stat.S_ISREG(st.st_mode):
        raise UnreadableWorkbook(f"{path} is {file_kind(st.st_mode)}, not a workbook file")
    size = st.st_size
    if size > MAX_FILE_BYTES:
        raise UnreadableWorkbook(f"{path.name} is too large: {size / 2**20:.0f} MB > "
                                 f"{MAX_FILE_BYTES / 2**20:.0f} MB")


def check_zip(path: Path) -> list[str]:
    """Check the file is a sane OOXML zip before parsing; return its entry names."""
    _check_path(path)
    with open(path, "rb") as f:
        head = f.read(512)
    if not zipfile.is_zipfile(path):
        kind = sniff(path, head)
        if kind == "ole":
            if path.suffix.lower() == ".xls":
                raise UnreadableWorkbook(f"{path.name} is a legacy Excel 97-2003 .xls file; "
                                         "save it as .xlsx (Excel Workbook) and submit again")
            raise UnreadableWorkbook(f"{path.name} is password-protected (encrypted) or a "
                                     "legacy .xls; remove the password and save as .xlsx")
        if kind == "an empty file":
            raise UnreadableWorkbook(f"{path.name} is an empty file; submit the saved .xlsx")
        if kind:
            raise UnreadableWorkbook(f"{path.name} is {kind}, not an Excel workbook; submit "
                                     "the .xlsx file")
        if head.startswith(b"PK"):
            raise UnreadableWorkbook(f"{path.name} is a truncated or damaged zip; save the "
                                     "workbook again and resubmit")
        raise UnreadableWorkbook(f"{path.name} is not an Excel workbook (.xlsx)")
    try:
        with zipfile.ZipFile(path) as z:
            infos = z.infolist()
    except (zipfile.BadZipFile, OSError, ValueError) as e:
        raise UnreadableWorkbook(f"{path.name} is a damaged zip ({e}); save the workbook "
                                 "again and resubmit") from None
    if len(infos) > MAX_ZIP_ENTRIES:
        raise UnreadableWorkbook(f"{path.name} is too large: {len(infos)} zip entries > "
                                 f"{MAX_ZIP_ENTRIES}")
    total = 0
    for info in infos:
        total += info.file_size
        if info.file_size > 2**20 and info.compress_size and \
                info.file_size / info.compress_size > MAX_COMPRESSION_RATIO:
            raise UnreadableWorkbook(
                f"{path.name} is too large: entry {info.filename} expands "
                f"{info.file_size / info.compress_size:.0f}:1 (a zip bomb?), limit "
                f"{MAX_COMPRESSION_RATIO}:1")
    if total > MAX_UNCOMPRESSED_BYTES:
        raise UnreadableWorkbook(f"{path.name} is too large: {total / 2**20:.0f} MB "
                                 f"uncompressed > {MAX_UNCOMPRESSED_BYTES / 2**20:.0f} MB")
    names = [i.filename for i in infos]
    if "content.xml" in names and "mimetype" in names:
        raise UnreadableWorkbook(f"{path.name} is an OpenDocument spreadsheet (.ods); save "
                                 "it as .xlsx, or grade it with --convert-ods")
    if "[Content_Types].xml" not in names or not any(n.startswith("xl/") for n in names):
        if "EncryptionInfo" in names:
            raise UnreadableWorkbook(f"{path.name} is password-protected; remove the "
                                     "password and save again")
        raise UnreadableWorkbook(f"{path.name} is a zip file but not an Excel workbook")
    return names


