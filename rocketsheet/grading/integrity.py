"""Integrity tokens and document metadata of a workbook.

A token is an HMAC-SHA256, under the course secret, of the team id, the team's inputs and the
assignment name. The builder stamps it, with the team id, into a custom document property and
a hidden defined name (places a student does not edit by accident). The token proves nothing
about the formulas: it says which team's inputs the file was built for.

Reading goes straight to the zip parts (``docProps/custom.xml``, ``docProps/core.xml``,
``docProps/app.xml``, the workbook part's ``revisionPtr``) of the one file given, after the
reader's zip limits, with an expat parser that refuses document type declarations.
"""

from __future__ import annotations

import hashlib
import hmac
import json
import os
import zipfile
from dataclasses import dataclass
from pathlib import Path

from ..errors import SecretError, StopParsing, XmlRefused
from ..xlsx.xmlparser import ExpatError, parse

#: The environment variable that may hold the course secret (instead of --secret-file).
SECRET_ENV = "ROCKETSHEET_SECRET"
#: The shortest secret accepted, in bytes.
MIN_SECRET_BYTES = 16
TOKEN_PREFIX = "rs1:"
PROP_TEAM, PROP_TOKEN = "rocketsheet_team", "rocketsheet_token"
NAME_TEAM, NAME_TOKEN = "RocketsheetTeam", "RocketsheetToken"
#: Largest metadata part read, bytes (a real one is a few kB).
MAX_PART_BYTES = 2 * 2**20


def load_secret(secret_file: str | Path | None = None, environ=os.environ) -> bytes:
    """The course secret: the file's bytes (one trailing newline dropped), else $ROCKETSHEET_SECRET."""
    if secret_file is not None:
        try:
            data = Path(secret_file).read_bytes()
        except OSError as e:
            raise SecretError(f"cannot read secret file {secret_file}: {e.strerror}") from None
        data = data.rstrip(b"\r\n")
        where = f"secret file {secret_file}"
    elif environ.get(SECRET_ENV):
        data = environ[SECRET_ENV].encode("utf-8")
        where = f"${SECRET_ENV}"
    else:
        raise SecretError(f"a course secret is needed: give --secret-file FILE or set "
                          f"{SECRET_ENV}")
    if len(data) < MIN_SECRET_BYTES:
        raise SecretError(f"{where} is too short: {len(data)} bytes, at least "
                          f"{MIN_SECRET_BYTES} needed")
    return data


def _canonical(team: str, inputs: dict, assignment: str) -> bytes:
    """The signed message: sorted JSON, floats by repr (exact), no whitespace."""
    return json.dumps({"v": 1, "team": team, "assignment": assignment, "inputs": inputs},
                      sort_keys=True, separators=(",", ":"), allow_nan=False).encode("utf-8")


def make_token(secret: bytes, team: str, inputs: dict, assignment: str) -> str:
    """``rs1:`` + the hex HMAC-SHA256 of (team, inputs by method, assignment)."""
    mac = hmac.new(secret, _canonical(team, inputs, assignment), hashlib.sha256)
    return TOKEN_PREFIX + mac.hexdigest()


def tokens_equal(a: str | None, b: str | None) -> bool:
    return bool(a) and bool(b) and hmac.compare_digest(str(a), str(b))


def stamp_workbook(wb, team: str, token: str) -> None:
    """Write the team id and token into an openpyxl Workbook before it is saved."""
    from openpyxl.packaging.custom import StringProperty
    from openpyxl.workbook.defined_name import DefinedName
    props = wb.custom_doc_props
    for name in (PROP_TEAM, PROP_TOKEN):
        if name in props.names:
            del props[name]
    props.append(StringProperty(name=PROP_TEAM, value=team))
    props.append(StringProperty(name=PROP_TOKEN, value=token))
    for name, value in ((NAME_TEAM, team), (NAME_TOKEN, token)):
        quoted = '"' + value.replace('"', '""') + '"'
        wb.defined_names[name] = DefinedName(name, attr_text=quoted, hidden=True)


@dataclass(frozen=True)
class Stamp:
    """What a file says about its team and token, from each place it is kept."""

    team_property: str | None = None
    token_property: str | None = None
    team_name: str | None = None          #: from the hidden defined name
    token_name: str | None = None

    @property
    def team(self) -> str | None:
        return self.team_property or self.team_name

    @property
    def token(self) -> str | None:
        return self.token_property or self.token_name

    @property
    def consistent(self) -> bool:
        """The property and the defined name agree (where both are present)."""
        pairs = ((self.team_property, self.team_name), (self.token_property, self.token_name))
        return all(a is None or b is None or a == b for a, b in pairs)


@dataclass(frozen=True)
class Metadata:
    """Document metadata used as evidence of copying (core, app and workbook parts)."""

    creator: str = ""
    last_modified_by: str = ""
    created: str = ""
    modified: str = ""
    revision: str = ""
    total_time_min: str = ""      #: app.xml TotalTime: minutes of editing
    application: str = ""
    document_id: str = ""         #: workbook.xml xr:revisionPtr documentId (Excel's file id)


def _local(tag: str) -> str:
    return tag.rsplit(" ", 1)[-1].rsplit(":", 1)[-1]


def _read_part(z: zipfile.ZipFile, name: str) -> bytes | None:
    try:
        info = z.getinfo(name)
    except KeyError:
        return None
    if info.file_size > MAX_PART_BYTES:
        return None
    with z.open(info) as f:
        return f.read(MAX_PART_BYTES + 1)[:MAX_PART_BYTES]


def _leaf_texts(data: bytes | None) -> dict[str, str]:
    """Text of each leaf element by local name (the first of each), for core/app parts."""
    out: dict[str, str] = {}
    if not data:
        return out
    stack: list = []

    def start(tag, a):
        stack.append([_local(tag), []])

    def end(tag):
        name, buf = stack.pop()
        out.setdefault(name, "".join(buf).strip())

    def text(d):
        if stack:
            stack[-1][1].append(d)
    try:
        parse(data, start, end, text, namespaces=True)
    except (ExpatError, XmlRefused, ValueError):
        return {}
    return out


def _custom_props(data: bytes | None) -> dict[str, str]:
    out: dict[str, str] = {}
    if not data:
        return out
    cur = {"name": None, "buf": []}

    def start(tag, a):
        if _local(tag) == "property":
            cur["name"], cur["buf"] = a.get("name"), []

    def end(tag):
        if _local(tag) == "property" and cur["name"] is not None:
            out.setdefault(cur["name"], "".join(cur["buf"]).strip())
            cur["name"] = None

    def text(d):
        if cur["name"] is not None:
            cur["buf"].append(d)
    try:
        parse(data, start, end, text, namespaces=True)
    except (ExpatError, XmlRefused, ValueError):
        return {}
    return out


def _document_id(data: bytes | None) -> str:
    found = {"id": ""}

    def start(tag, a):
        if _local(tag) == "revisionPtr":
            found["id"] = next((v for k, v in a.items() if _local(k) == "documentId"), "")
            raise StopParsing
        if _local(tag) == "sheets":
            raise StopParsing
    try:
        parse(data or b"", start, namespaces=True)
    except (StopParsing, ExpatError, XmlRefused, ValueError):
        pass
    return found["id"]


def _unquote_name(text: str | None) -> str | None:
    """A defined name's constant text: '"abc"' -> 'abc' (None for anything else)."""
    if not text:
        return None
    t = text.strip()
    if t.startswith("="):
        t = t[1:]
    if len(t) >= 2 and t[0] == '"' and t[-1] == '"':
        return t[1:-1].replace('""', '"')
    return None


def read_stamp_and_metadata(path: str | Path, names: dict | None = None) -> tuple[Stamp, Metadata]:
    """The team/token stamp and the metadata of one file.

    ``names`` are the defined names the workbook reader already found (upper case); without
    them the defined names are not consulted. A part that is missing or unreadable gives empty
    values, never an error: the file itself was already read by the workbook reader.
    """
    try:
        with zipfile.ZipFile(path) as z:
            custom = _custom_props(_read_part(z, "docProps/custom.xml"))
            core = _leaf_texts(_read_part(z, "docProps/core.xml"))
            app = _leaf_texts(_read_part(z, "docProps/app.xml"))
            doc_id = _document_id(_read_part(z, "xl/workbook.xml"))
    except (OSError, zipfile.BadZipFile, ValueError):
        custom, core, app, doc_id = {}, {}, {}, ""
    names = names or {}
    stamp = Stamp(custom.get(PROP_TEAM) or None, custom.get(PROP_TOKEN) or None,
                  _unquote_name(names.get(NAME_TEAM.upper())),
                  _unquote_name(names.get(NAME_TOKEN.upper())))
    meta = Metadata(core.get("creator", ""), core.get("lastModifiedBy", ""),
                    core.get("created", ""), core.get("modified", ""), core.get("revision", ""),
                    app.get("TotalTime", ""), app.get("Application", ""), doc_id)
    return stamp, meta
