"""Excel's 1900 date system, and date or time text read as Excel reads it where a number is
wanted ("29/02/1900" in AVERAGE, "1987-08-26" in VALUE).

A serial is days since 1899-12-31, with Excel's (Lotus's) 29 February 1900, serial 60; the
time of day is its fraction. No date before 1900 exists.

Which order a numeric date is read in depends on the locale of the Excel that reads it. The
rule here: ISO (year first: ``1987-08-26``, ``1987/8/26``) always; then month first, as an
en-US Excel reads ``8/26/1987`` (Microsoft's DATEVALUE page); then day first when that is
the only valid reading (``26/08/1987``, ``29/02/1900``, as a day-first Excel reads them).
Text valid in both orders (``3/4/2020``) is read month first. Month names (``26-Aug-1987``,
``Aug 26, 1987``, ``26 August 1987``), a missing year (``26/08``: this year), two-digit
years (00-29: 2000s, 30-99: 1900s), and a time (``14:30``, ``2:30:15 PM``) alone or after the
date, are read too.
"""

from __future__ import annotations

import datetime
import re

_EPOCH = datetime.date(1899, 12, 30)
MONTHS = {m: i + 1 for i, m in enumerate(
    ("jan", "feb", "mar", "apr", "may", "jun", "jul", "aug", "sep", "oct", "nov", "dec"))}

_TIME = r"(?P<h>\d{1,2}):(?P<mi>\d{1,2})(?::(?P<s>\d{1,2}(?:\.\d*)?))?\s*(?P<ap>[AaPp][Mm])?"
_TIME_ALONE = re.compile(rf"\s*(?:{_TIME}|(?P<h2>\d{{1,2}})\s*(?P<ap2>[AaPp][Mm]))\s*$")
_NUMERIC = re.compile(r"\s*(\d{1,4})([-/.])(\d{1,2})(?:\2(\d{1,4}))?(?:\s+(?P<rest>.*))?$")
_NAMED = re.compile(r"\s*(?:(\d{1,2})[-\s/]+([A-Za-z]{3,9})\.?(?:[-\s/,]+(\d{2,4}))?"
                    r"|([A-Za-z]{3,9})\.?[-\s/]+(\d{1,2})(?:[-\s/,]+(\d{2,4}))?)"
                    r"(?:\s+(?P<rest>.*))?$")


def serial(year: int, month: int, day: int):
    """The serial of a calendar date, or None when there is no such date in Excel."""
    if year == 1900 and month == 2 and day == 29:
        return 60.0
    try:
        d = datetime.date(year, month, day)
    except ValueError:
        return None
    if year < 1900 or year > 9999:
        return None
    n = (d - _EPOCH).days
    return float(n if n > 60 else n - 1)


def _year(text: str | None):
    if text is None:
        return datetime.date.today().year
    y = int(text)
    if len(text) <= 2:
        return y + (2000 if y < 30 else 1900)
    return y


def _month(name: str):
    name = name.lower()
    for key, n in MONTHS.items():
        if name.startswith(key) and (len(name) == 3 or name in (
                "january", "february", "march", "april", "june", "july", "august",
                "september", "sept", "october", "november", "december")):
            return n
    return None


def time_fraction(text: str):
    """A time of day ("14:30", "2:30:15 PM", "2 PM") as a fraction of a day, or None."""
    m = _TIME_ALONE.match(text)
    if m is None:
        return None
    if m.group("h2") is not None:
        h, mi, s, ap = int(m.group("h2")), 0, 0.0, m.group("ap2")
    else:
        h, mi = int(m.group("h")), int(m.group("mi"))
        s, ap = float(m.group("s") or 0), m.group("ap")
    if ap:
        if not 1 <= h <= 12:
            return None
        h = h % 12 + (12 if ap.lower() == "pm" else 0)
    if mi > 59 or s >= 60 or h > 9999:
        return None
    return (h * 3600 + mi * 60 + s) / 86400


def _with_time(day, rest):
    if day is None:
        return None
    if rest is None or not rest.strip():
        return day
    t = time_fraction(rest)
    return None if t is None else day + t


def date_text(text: str):
    """The serial a date and/or time text stands for, or None when it is neither."""
    m = _NUMERIC.match(text)
    if m is not None:
        a, _, b, c = m.group(1), m.group(2), m.group(3), m.group(4)
        rest = m.group("rest")
        if len(a) > 2:                                   # year first (ISO)
            if c is None or len(c) > 2:
                return None
            return _with_time(serial(int(a), int(b), int(c)), rest)
        if c is not None and len(c) == 3:
            return None
        y = _year(c)
        day = serial(y, int(a), int(b))                  # month first (en-US)
        if day is None:
            day = serial(y, int(b), int(a))              # else day first
        return _with_time(day, rest)
    m = _NAMED.match(text)
    if m is not None:
        if m.group(1) is not None:
            d, mon, y = m.group(1), m.group(2), m.group(3)
        else:
            mon, d, y = m.group(4), m.group(5), m.group(6)
        month = _month(mon)
        if month is None:
            return None
        return _with_time(serial(_year(y), month, int(d)), m.group("rest"))
    return time_fraction(text)
