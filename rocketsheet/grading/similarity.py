"""Copies across a batch: pairs of submissions with evidence that one was copied from the other.

Evidence, each stated in words for a person to judge (it never changes a grade):

* byte-identical files (same sha256);
* the same formulas and numbers once labels are set aside: every formula cell and number
  cell is hashed by sheet position, row and column (text cells, such as labels and the
  programmer's name, and sheet titles are left out), then whatever most of the batch shares
  (the template's numbers, the formulas everyone writes) is removed; two files whose
  remainders are equal and not small are reported;
* the same document metadata: last saved by, save time, Excel's document id;
* the same team's integrity token in two files.

What every copy of our template shares (its creator, its creation time, its own numbers and
formulas) is not evidence: creator and creation time are never compared, and items shared by
most files are dropped. Generic account names ("user", "Microsoft Office User", ...) and
metadata values shared by many files are not evidence either.
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from itertools import combinations
from pathlib import Path

from ..xlsx.safetext import csv_field

#: A remainder this small (items) is not evidence of anything.
MIN_ITEMS = 3
#: Items (or metadata values) found in more than this fraction of the files are common.
COMMON_FRACTION = 0.5
#: ... and a metadata value shared by at least this many files is a lab account, not a person.
COMMON_META_FILES = 4
GENERIC_NAMES = {"", "user", "users", "admin", "administrator", "owner", "student", "guest",
                 "microsoft office user", "windows user", "office user", "utilisateur",
                 "benutzer", "usuario", "unknown", "openpyxl", "rocketsheet"}
SIMILAR_FIELDS = ("file_a", "file_b", "kinds", "evidence")


@dataclass(frozen=True)
class Pair:
    a: str
    b: str
    kinds: tuple          #: "identical file", "same formulas and numbers", "same last saved by",
    evidence: tuple       #: ... "same save time", "same document id", "same token"; and words


def _course(d: dict | None) -> dict:
    return (d or {}).get("course") or {}


def find_pairs(entries: list[dict], roster=None) -> list[Pair]:
    """Pairs with evidence. ``entries``: dicts with file, sha256 and report (or None).

    With a ``roster``, two files whose remainder holds only numbers are not evidence when the
    roster gave both teams the same inputs.
    """
    n = len(entries)
    courses = [_course(e.get("report")) for e in entries]
    # -- fingerprints, without what most of the batch shares --------------------------------
    sets = []
    for c in courses:
        fp = c.get("fingerprint") or {}
        sets.append((frozenset(fp.get("formulas") or ()), frozenset(fp.get("numbers") or ())))
    counts: dict = {}
    for f, nums in sets:
        for item in f | nums:
            counts[item] = counts.get(item, 0) + 1
    have = sum(1 for f, nums in sets if f or nums)
    limit = max(2, COMMON_FRACTION * have)
    common = {k for k, v in counts.items() if v > limit}
    rest = [(f - common, nums - common) for f, nums in sets]
    # -- metadata values that are too common to mean anything -------------------------------
    meta_keys = (("last_modified_by", "same last saved by"), ("modified", "same save time"),
                 ("document_id", "same document id"))
    meta_counts: dict = {}
    for c in courses:
        m = c.get("metadata") or {}
        for k, _ in meta_keys:
            v = str(m.get(k) or "").strip()
            if v:
                meta_counts[(k, v.lower())] = meta_counts.get((k, v.lower()), 0) + 1
    pairs = []
    for i, j in combinations(range(n), 2):
        a, b = entries[i], entries[j]
        kinds, words = [], []
        if a.get("sha256") and a.get("sha256") == b.get("sha256"):
            kinds.append("identical file")
            words.append(f"byte-identical files (sha256 {a['sha256'][:12]}...)")
        (fa, na), (fb, nb) = rest[i], rest[j]
        size = len(fa) + len(na)
        if size >= MIN_ITEMS and fa == fb and na == nb and "identical file" not in kinds:
            same_inputs = False
            if roster is not None and not fa:
                ta = roster.get((courses[i].get("roster") or {}).get("team"))
                tb = roster.get((courses[j].get("roster") or {}).get("team"))
                same_inputs = ta is not None and tb is not None and \
                    roster.signed_inputs(ta) == roster.signed_inputs(tb)
            if not same_inputs:
                kinds.append("same formulas and numbers")
                words.append(f"the same {len(fa)} formula(s) and {len(na)} number(s) that the "
                             "rest of the class does not share (labels and names aside)")
        ma, mb = courses[i].get("metadata") or {}, courses[j].get("metadata") or {}
        for k, kind in meta_keys:
            va, vb = str(ma.get(k) or "").strip(), str(mb.get(k) or "").strip()
            if not va or va.lower() != vb.lower():
                continue
            if k == "last_modified_by" and va.lower() in GENERIC_NAMES:
                continue
            if k == "modified" and not (ma.get("last_modified_by") or mb.get("last_modified_by")):
                continue    # never saved by a person: the build time the template carries
            if meta_counts.get((k, va.lower()), 0) >= COMMON_META_FILES or \
                    meta_counts.get((k, va.lower()), 0) > COMMON_FRACTION * n and n > 2:
                continue
            kinds.append(kind)
            words.append({"last_modified_by": f"both last saved by {va!r}",
                          "modified": f"both saved at {va}",
                          "document_id": f"the same Excel document id {va}"}[k])
        ra, rb = courses[i].get("roster") or {}, courses[j].get("roster") or {}
        if ra.get("token_team") and ra.get("token_team") == rb.get("token_team"):
            kinds.append("same token")
            words.append(f"both carry team {ra['token_team']}'s integrity token"
                         + (f" (submitted as teams {ra.get('team')} and {rb.get('team')})"
                            if ra.get("team") != rb.get("team") else ""))
        if not kinds:
            continue
        # supporting detail, never evidence alone
        pa = (a.get("report") or {}).get("programmer") or ""
        pb = (b.get("report") or {}).get("programmer") or ""
        if pa and pa.strip().lower() == pb.strip().lower():
            words.append(f"the same programmer name {pa.strip()!r}")
        if ma.get("total_time_min") and ma.get("total_time_min") == mb.get("total_time_min") \
                and ma.get("revision") and ma.get("revision") == mb.get("revision"):
            words.append(f"the same edit history (revision {ma['revision']}, "
                         f"{ma['total_time_min']} min of editing)")
        pairs.append(Pair(str(a["file"]), str(b["file"]), tuple(kinds), tuple(words)))
    return pairs


def csv_cell(value) -> str:
    """A text cell of our CSVs (similar.csv, the LMS gradebooks): safetext's OWASP rule,
    with numbers-as-text quoted too (a name of "-1" is text, not a number)."""
    return csv_field(value, keep_numbers=False)


def check_similar_target(path: str | Path) -> None:
    """Raise OutputExists unless ``path`` is free or a similar.csv of ours."""
    path = Path(path)
    if path.exists():
        try:
            with open(path, newline="", encoding="utf-8") as f:
                head = next(csv.reader(f), [])
        except (OSError, UnicodeDecodeError, csv.Error):
            head = []
        if tuple(head) != SIMILAR_FIELDS:
            from ..errors import OutputExists
            raise OutputExists(f"{path} exists and is not a similar.csv written by rocketsheet; "
                               "move it away")


def write_similar_csv(path: str | Path, pairs: list[Pair]) -> Path:
    """similar.csv: one row per pair; never replaces a file that is not a similar.csv of ours."""
    from ..xlsx.atomic import replacing
    path = Path(path)
    check_similar_target(path)
    with replacing(path, ".similar-", ".csv.part", newline="", encoding="utf-8") as f:
        w = csv.writer(f)
        w.writerow(SIMILAR_FIELDS)
        for p in pairs:
            w.writerow([csv_cell(p.a), csv_cell(p.b), csv_cell("; ".join(p.kinds)),
                        csv_cell("; ".join(p.evidence))])
    return path
