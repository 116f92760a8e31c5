"""Copies across a batch: pairs of submissions with evidence that one was copied from the other.

Evidence, each stated in words for a person to judge (it never changes a grade):

* byte-identical files (same sha256);
* the same structure (grading/structure.py: each fill-down column's formula, the other
  formulas, the typed numbers, all normalised so that tab order, position, labels and the
  spreadsheet that saved the file do not count), once whatever most of the class shares is
  subtracted: every item weighs log(files / files that have it), and an item more than half
  the class has weighs nothing. Two scores, each a weighted Jaccard index of the two files'
  items (counts taken as 1 + log2 n, so a long run of one formula is not a hundred items):
  formulas alone ("same formulas", which a copy whose inputs were changed keeps), and
  formulas with numbers ("same formulas and numbers"); and, where the whole files are not
  alike, the formulas of each part alone ("same part formulas": the items of the sheets of
  one role, weighed as above), so that one or two parts pasted from another file into an
  otherwise honest workbook are found while an honest class, whose parts share only what
  most of the class shares, raises no pair. One part alike alone must also carry enough
  rare weight (single_part_evidence): one team habit shapes many formulas of a small part,
  so two honest teams can write a whole part alike;
* the same mistake (a failed check with the same wrong value) that no other file of a class
  of 8 or more makes, where the two files' formulas are also alike whole in parts weighing
  half a part: a pasted part carries its original's mistakes ("same mistake");
* the same document metadata: last saved by, save time, Excel's document id;
* the same team's integrity token in two files.

What every copy of our template shares (its creator, its creation time, its own numbers and
formulas) is not evidence: creator and creation time are never compared, and items shared by
most files weigh nothing. Generic account names ("user", "Microsoft Office User", ...) and
metadata values shared by many files are not evidence either.

The scores are exact, from an inverted index of the items (only pairs that share an item are
scored). MinHash (datasketch) was weighed and not taken: it estimates the plain Jaccard index
of sets, where this needs a weighted one with the class's own weights, its estimate is noisy
right where a threshold decides, and a class (tens to a few hundred files) is small enough to
score exactly in milliseconds.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from itertools import combinations
from pathlib import Path

from ..xlsx.safetext import csv_field
from .structure import item_role

#: Fewest items, not common in the class, that two files must share to be evidence.
MIN_ITEMS = 5
#: Items (or metadata values) found in more than this fraction of the files are common.
COMMON_FRACTION = 0.5
#: ... and a metadata value shared by at least this many files is a lab account, not a person.
COMMON_META_FILES = 4
#: Fewest formula items, not common in the class, behind "same formulas" below SURE_FORMULAS:
#: 71 % of 5 is three or four formulas alike, which two honest teams of a class that writes the
#: paper's formulas one way reach (corpus36's t17 and t38, 0.71 of 5); the copies of nine
#: held-out classes alike in 60 % or more share 8 to 69.
MIN_FORMULA_ITEMS = 8
#: ... where fewer are shared, they must all be alike
SURE_FORMULAS = 0.95
#: Structure scores (weighted Jaccard, 0-1) from which a pair is reported. An honest class
#: (corpus20 of tests/data: 30 teams) stays under 0.25, its 13 planted copies score 0.86-1.
SAME_FORMULAS = 0.6
SAME_STRUCTURE = 0.6
#: A part's formulas alone (the items of the sheets of that role), from which a pair is
#: reported when the whole files are not alike: one or two parts pasted into an otherwise
#: honest workbook. Set on tests/data/corpus20 (see tests/grading/test_partial_copies.py).
SAME_PART = 0.8
#: ... with at least this many of that part's formula items, not common in the class, shared
#: (an honest pair of corpus20 shares at most 6, in the Field Log; a copied Numerical or Web
#: Numerical part 7 to 16).
MIN_PART_ITEMS = 8
#: ... and each of two parts alike together, when neither is alike in MIN_PART_ITEMS alone:
#: in this many items, each part whole (every formula of it the class does not share alike:
#: a pasted part is; two honest teams alike in two parts at once differ somewhere, as
#: corpus28's honest look-alikes alike in a Field Log and 83 % of a Simplified sheet do).
MIN_CORROBORATING_ITEMS = 2
WHOLE_PART = 0.999
#: ... or, whatever their number of formulas, two parts alike whole that together carry this
#: many times one part's weight (honest pairs of seven held-out classes: at most 1.08)
TWO_WHOLE_PARTS = 1.5
#: A mistake two files make with the same wrong value, and no other file of the class, is
#: evidence where their formulas are also alike whole in parts weighing this much of one
#: part's weight (corpus36's partial copy of a Numerical part and a Field Log that carried
#: its original's population SD: 0.99; nine held-out classes share no rare mistake honestly)
SHARED_MISTAKE_PARTS = 0.5
#: ... in a class of at least this many files (in a smaller one, rare means little)
SHARED_MISTAKE_CLASS = 8
GENERIC_NAMES = {"", "user", "users", "admin", "administrator", "owner", "student", "guest",
                 "microsoft office user", "windows user", "office user", "utilisateur",
                 "benutzer", "usuario", "unknown", "openpyxl", "rocketsheet"}
SIMILAR_FIELDS = ("file_a", "file_b", "kinds", "evidence")
#: The fingerprint's kinds of items (grading/structure.py), and those that are formulas.
ITEM_KINDS = ("columns", "shapes", "constants")
FORMULA_KINDS = ("columns", "shapes")
#: The sheet roles compared part by part, and their names in the evidence.
PART_TITLES = {"simplified": "Simplified", "numerical": "Numerical", "fm": "Fehskens-Malewicki",
               "web": "Web Numerical", "fieldlog": "Field Log"}
PART_ROLES = frozenset(PART_TITLES)


@dataclass(frozen=True)
class Pair:
    a: str
    b: str
    kinds: tuple          #: "identical file", "same formulas", "same part formulas",
    #:                       "same mistake", "same formulas and numbers",
    evidence: tuple       #: "same last saved by", "same save time", "same document id",
    #:                       "same token"; and the evidence in words


def _course(d: dict | None) -> dict:
    return (d or {}).get("course") or {}


def _mistakes(report: dict | None) -> dict:
    """{(check, wrong value to 6 digits): its words} of a report's own mistakes: the failed
    checks no other failed check explains, with a number found (the course's checks aside)."""
    out = {}
    for c in (report or {}).get("checks") or ():
        name, found = str(c.get("name") or ""), c.get("found")
        if c.get("passed") or c.get("downstream") or name.startswith("Roster") or \
                "team inputs" in name or isinstance(found, bool) or \
                not isinstance(found, (int, float)) or not math.isfinite(found):
            continue
        out[(name, float(f"{found:.6g}"))] = f"{name.split(': ', 1)[-1]} = {found:.6g}"
    return out


def _shared_mistake(like, mine: dict, theirs: dict, counts: dict, n: int) -> str:
    """The words of a mistake only these two files make, where their formulas are alike
    whole in parts weighing SHARED_MISTAKE_PARTS of a part ("" where not)."""
    shared = sorted(k for k in mine.keys() & theirs.keys() if counts.get(k) == 2)
    whole = [(role, w) for role, score, _, w in like.parts if score >= WHOLE_PART]
    if n < SHARED_MISTAKE_CLASS or not shared or \
            sum(w for _, w in whole) < SHARED_MISTAKE_PARTS * like.single_part:
        return ""
    return ("the same mistake, which no other file of the class makes: "
            + "; ".join(mine[k] for k in shared[:2]) + " in both, and the same formulas in "
            + " and ".join(f"the {PART_TITLES.get(role, role)} part" for role, _ in whole)
            + " (alike whole in the formulas the rest of the class does not share)")


@dataclass(frozen=True)
class Likeness:
    """How alike two files' structures are, common items subtracted."""

    formulas: float = 0.0            #: weighted Jaccard index of the formulas alone, 0-1
    everything: float = 0.0          #: ... of formulas and numbers
    shared_formulas: int = 0         #: items not common in the class that both have
    shared_numbers: int = 0
    #: per sheet role (part): (role, weighted Jaccard index of its formulas, items shared,
    #: their weight: the sum of log(files / files that have it) over the items shared)
    parts: tuple = ()
    #: one part alike alone is evidence from this shared weight (single_part_evidence)
    single_part: float = 0.0
    #: ... and two small parts alike together from this one (two_parts_evidence)
    two_parts: float = 0.0


def likeness(fingerprints: list[dict | None]) -> dict[tuple[int, int], Likeness]:
    """The structure scores of every pair of files that shares an item (others are 0)."""
    n_files = sum(1 for fp in fingerprints if fp)
    common = max(2.0, COMMON_FRACTION * n_files)
    postings: dict = {}
    for i, fp in enumerate(fingerprints):
        for kind in ITEM_KINDS:
            for item, count in ((fp or {}).get(kind) or {}).items():
                postings.setdefault((kind, item), []).append((i, 1.0 + math.log2(max(count, 1))))
    weight = {k: math.log(n_files / len(v)) for k, v in postings.items()
              if len(v) <= common and n_files > 1}
    totals = [[0.0, 0.0] for _ in fingerprints]      # per file: formulas, numbers
    by_role: list[dict] = [{} for _ in fingerprints]   # per file: role -> its formulas
    for key, w in weight.items():
        slot = 0 if key[0] in FORMULA_KINDS else 1
        role = item_role(key[1])
        for i, c in postings[key]:
            totals[i][slot] += w * c
            if slot == 0 and role in PART_ROLES:
                by_role[i][role] = by_role[i].get(role, 0.0) + w * c
    inter: dict = {}
    for key, w in weight.items():
        plist = postings[key]
        if len(plist) < 2 or w <= 0:
            continue
        slot = 0 if key[0] in FORMULA_KINDS else 1
        role = item_role(key[1]) if slot == 0 else ""
        for (i, ci), (j, cj) in combinations(plist, 2):
            acc = inter.setdefault((i, j), [0.0, 0.0, 0, 0, {}])
            acc[slot] += w * min(ci, cj)
            acc[2 + slot] += 1
            if role in PART_ROLES:
                part = acc[4].setdefault(role, [0.0, 0])
                part[0] += w * min(ci, cj)
                part[1] += 1
    out = {}
    for (i, j), (f, k, nf, nk, roles) in inter.items():
        f_union = totals[i][0] + totals[j][0] - f
        all_union = f_union + totals[i][1] + totals[j][1] - k
        parts = []
        for role, (pf, n) in sorted(roles.items()):
            union = by_role[i].get(role, 0.0) + by_role[j].get(role, 0.0) - pf
            parts.append((role, pf / union if union > 0 else 0.0, n, pf))
        out[(i, j)] = Likeness(f / f_union if f_union > 0 else 0.0,
                               (f + k) / all_union if all_union > 0 else 0.0, nf, nk,
                               tuple(parts), single_part_evidence(n_files),
                               two_parts_evidence(n_files))
    return out


def single_part_evidence(n_files: int) -> float:
    """The shared weight from which one part alike, alone, is evidence of a copy.

    A part is a dozen small formulas, and two honest teams can write all of them alike: a
    team's habits (the $ anchoring, spaces, names, the order of a product) each shape many
    formulas at once, so formulas alike are far from independent evidence. The bound is that
    of a chance match among every pair and part of the class, ln(pairs x parts), counted
    twice for that dependence. Two parts alike are evidence at the usual thresholds."""
    pairs = max(1, n_files * (n_files - 1) // 2)
    return 2.0 * math.log(pairs * len(PART_ROLES))


def same_formulas(like) -> bool:
    """Whether two files' formulas alone are alike enough to be evidence (a copy whose
    inputs were changed keeps them)."""
    return like.formulas >= SAME_FORMULAS and (
        like.shared_formulas >= MIN_FORMULA_ITEMS or
        like.formulas >= SURE_FORMULAS and like.shared_formulas >= MIN_ITEMS)


def copied_parts(like: Likeness) -> list:
    """(role, score, items) of the parts whose formulas alone are alike (SAME_PART), else [].

    Either one part is alike in MIN_PART_ITEMS items or more (a copy of that part; alone, its
    shared weight must also reach like.single_part), beside any other part alike in MIN_ITEMS;
    or two parts or more are alike whole (WHOLE_PART) in MIN_CORROBORATING_ITEMS each,
    MIN_PART_ITEMS together, and together carry like.two_parts. The second case is a copy of two small parts (a
    Fehskens-Malewicki sheet and a Field Log, say), each of which has few formulas the class
    does not share: two parts alike at once are two separate habits alike. Or, third, one part
    whole in MIN_PART_ITEMS items and another whole in any number, with like.single_part
    together: a large part pasted with a part that is the class's common way but for a
    formula or two. Or, fourth, two parts whole, each with like.two_parts, together
    TWO_WHOLE_PARTS times like.single_part."""
    alike = [(role, score, n, weight) for role, score, n, weight in like.parts
             if score >= SAME_PART and n >= MIN_CORROBORATING_ITEMS]
    strong = [a for a in alike if a[2] >= MIN_ITEMS]
    if any(n >= MIN_PART_ITEMS for _, _, n, _ in strong) and \
            (len(strong) > 1 or strong[0][3] >= like.single_part):
        return [(role, score, n) for role, score, n, _ in strong]
    whole = [a for a in alike if a[1] >= WHOLE_PART]
    if len(whole) > 1 and sum(n for _, _, n, _ in whole) >= MIN_PART_ITEMS and \
            sum(w for _, _, _, w in whole) >= like.two_parts:
        return [(role, score, n) for role, score, n, _ in whole]
    # a large part whole, with a second part whole in even one rare formula, and one part's
    # weight together: a Numerical sheet pasted with a Field Log that is the class's common
    # way but for one formula (two habits alike at once, the second a small one)
    big = [(role, score, n, w) for role, score, n, w in like.parts
           if score >= WHOLE_PART and n >= MIN_PART_ITEMS]
    if big:
        others = [(role, score, n, w) for role, score, n, w in like.parts
                  if score >= WHOLE_PART and (role, score, n, w) != big[0]]
        if others and big[0][3] + sum(w for *_, w in others) >= like.single_part:
            return [(role, score, n) for role, score, n, _ in [big[0]] + others]
    # two parts alike whole, each with the weight two parts at once need, together half as
    # much again as one part alone: a rare formula pasted with each (a copied mistake's
    # statistics row in the Field Log, say), however few formulas each part has
    weights = sorted((w for _, score, _, w in like.parts if score >= WHOLE_PART), reverse=True)
    if len(weights) > 1 and weights[1] >= like.two_parts and \
            sum(weights) >= TWO_WHOLE_PARTS * like.single_part:
        return [(role, score, n) for role, score, n, _ in like.parts if score >= WHOLE_PART]
    return []


def two_parts_evidence(n_files: int) -> float:
    """The shared weight from which two parts alike together, neither enough alone, are
    evidence: the bound of a chance match of two parts at once among every pair and pair of
    parts of the class, ln(pairs x C(parts, 2)). Unlike one part's bound it is not doubled:
    two parts are written by two sets of habits, so their likeness is two pieces of evidence,
    not one."""
    pairs = max(1, n_files * (n_files - 1) // 2)
    k = len(PART_ROLES)
    return math.log(pairs * k * (k - 1) // 2)


def _whole_minute(stamp: str) -> bool:
    """Whether a save time has no seconds (2026-11-10T06:08:00Z): a clock rounded to the
    minute, which two teams' files of a week share by chance one class in twenty."""
    body = stamp.rstrip("Zz").split("+")[0].split(".")[0]
    return len(body) >= 19 and body[16:19] == ":00"


def _same_inputs(roster, ra: dict, rb: dict) -> bool:
    """Whether the roster gave both files' teams the same inputs."""
    if roster is None:
        return False
    ta, tb = roster.get(ra.get("team")), roster.get(rb.get("team"))
    return ta is not None and tb is not None and \
        roster.signed_inputs(ta) == roster.signed_inputs(tb)


def _member_of_both(roster, ra: dict, rb: dict, name: str) -> bool:
    """Whether the roster lists a member of this name in both files' teams."""
    if roster is None:
        return False
    teams = [roster.get(r.get("team")) for r in (ra, rb)]
    return all(t is not None and name.strip().lower() in {m.lower() for m in t.members}
               for t in teams)


def find_pairs(entries: list[dict], roster=None) -> list[Pair]:
    """Pairs with evidence. ``entries``: dicts with file, sha256 and report (or None).

    With a ``roster``, two files of one team are not a pair (the newer counts), and two files
    alike only in their numbers are not evidence when the roster gave both teams the same
    inputs.
    """
    n = len(entries)
    courses = [_course(e.get("report")) for e in entries]
    alike = likeness([c.get("fingerprint") for c in courses])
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
    mistakes = [_mistakes(e.get("report")) for e in entries]
    mistake_counts: dict = {}
    for m in mistakes:
        for k in m:
            mistake_counts[k] = mistake_counts.get(k, 0) + 1
    pairs = []
    for i, j in combinations(range(n), 2):
        a, b = entries[i], entries[j]
        ra, rb = courses[i].get("roster") or {}, courses[j].get("roster") or {}
        if ra.get("team") and str(ra.get("team")).lower() == str(rb.get("team")).lower():
            continue        # one team's own files (a resubmission), which the summary orders
        kinds, words = [], []
        if a.get("sha256") and a.get("sha256") == b.get("sha256"):
            kinds.append("identical file")
            words.append(f"byte-identical files (sha256 {a['sha256'][:12]}...)")
        like = alike.get((i, j))
        if like is not None and "identical file" not in kinds:
            parts = copied_parts(like)
            if same_formulas(like):
                kinds.append("same formulas")
                words.append(f"the same formulas: {100 * like.formulas:.0f} % alike in the "
                             f"{like.shared_formulas} formula(s) the rest of the class does "
                             "not share, whatever their sheets, places and labels"
                             + ("" if like.everything >= SAME_STRUCTURE else
                                " (their numbers differ: the inputs were changed)"))
            elif parts:
                kinds.append("same part formulas")
                words.append("the same formulas in " + " and ".join(
                    f"the {PART_TITLES.get(role, role)} part ({100 * score:.0f} % alike in "
                    f"{n} formula(s) the rest of the class does not share)"
                    for role, score, n in parts)
                    + f", while the whole workbooks are {100 * like.formulas:.0f} % alike: "
                    "that part pasted into an otherwise different workbook")
            elif slip := _shared_mistake(like, mistakes[i], mistakes[j], mistake_counts, n):
                kinds.append("same mistake")
                words.append(slip)
            if like.everything >= SAME_STRUCTURE and \
                    like.shared_formulas + like.shared_numbers >= MIN_ITEMS and \
                    (like.shared_formulas or not _same_inputs(roster, ra, rb)):
                kinds.append("same formulas and numbers")
                words.append(f"the same formulas and numbers: {100 * like.everything:.0f} % "
                             f"alike in the {like.shared_formulas} formula(s) and "
                             f"{like.shared_numbers} number(s) the rest of the class does not "
                             "share (labels and names aside)")
        ma, mb = courses[i].get("metadata") or {}, courses[j].get("metadata") or {}
        for k, kind in meta_keys:
            va, vb = str(ma.get(k) or "").strip(), str(mb.get(k) or "").strip()
            if not va or va.lower() != vb.lower():
                continue
            if k == "last_modified_by" and va.lower() in GENERIC_NAMES:
                continue
            if k == "last_modified_by" and _member_of_both(roster, ra, rb, va):
                continue    # two students of one name, each in the team that saved its file
            if k == "modified" and not (ma.get("last_modified_by") or mb.get("last_modified_by")):
                continue    # never saved by a person: the build time the template carries
            if k == "modified" and _whole_minute(va) and not kinds:
                continue    # a time to the minute (:00 s) is shared by chance: not alone
            if meta_counts.get((k, va.lower()), 0) >= COMMON_META_FILES or \
                    meta_counts.get((k, va.lower()), 0) > COMMON_FRACTION * n and n > 2:
                continue
            kinds.append(kind)
            words.append({"last_modified_by": f"both last saved by {va!r}",
                          "modified": f"both saved at {va}",
                          "document_id": f"the same Excel document id {va}"}[k])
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
