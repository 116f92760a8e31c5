"""Table 1, the fall 2015 field log: reading it and its statistics.

Unknown values ("?", "n/a") stay empty (None) with their flag, never 0, so that the statistics
skip them.
"""

from __future__ import annotations

import csv
import io
import math
import statistics
from dataclasses import dataclass

from .presets import field_log_text

#: The numeric columns of Table 1, in the paper's row order: (key, label, unit).
COLUMNS = (
    ("launch_mass_kg", "Launch Mass", "kg"),
    ("apogee_m", "Apogee", "m"),
    ("parachute_ejection_m", "Parachute Ejection", "m"),
    ("max_speed_mps", "Maximum Speed", "m/sec"),
    ("descent_speed_mps", "Descent Speed", "m/sec"),
    ("thrust_time_s", "Thrust Time", "sec"),
    ("coast_time_s", "Coast Time", "sec"),
    ("apogee_to_eject_s", "Apogee to Eject Time", "sec"),
    ("total_flight_time_s", "Total Flight Time", "sec"),
    ("peak_acceleration_g", "Peak Acceleration", "G"),
    ("average_acceleration_g", "Average Acceleration", "G"),
)


@dataclass(frozen=True)
class Launch:
    sequence: int
    rocket_id: str
    rocket_id_flag: str
    values: dict            #: column key -> float or None
    flags: dict             #: column key -> flag text ("" for none)


@dataclass(frozen=True)
class ColumnStats:
    count: int
    mean: float
    stdev: float            #: sample standard deviation
    minimum: float
    maximum: float


def read_field_log(text: str | None = None) -> list[Launch]:
    """Parse the field-log CSV (Table 1 by default)."""
    text = field_log_text() if text is None else text
    lines = [ln for ln in io.StringIO(text) if not ln.startswith("#")]
    launches = []
    for row in csv.DictReader(lines):
        values = {k: (float(row[k]) if row[k].strip() else None) for k, _, _ in COLUMNS}
        flags = {k: row[k + "_flag"] for k, _, _ in COLUMNS}
        launches.append(Launch(int(row["launch_sequence"]), row["rocket_id"],
                               row["rocket_id_flag"], values, flags))
    return launches


def column_stats(values: list[float | None]) -> ColumnStats:
    """Count, mean, sample SD, min and max of the known values (blanks skipped)."""
    known = [v for v in values if v is not None]
    if not known:
        return ColumnStats(0, math.nan, math.nan, math.nan, math.nan)
    sd = statistics.stdev(known) if len(known) > 1 else math.nan
    return ColumnStats(len(known), statistics.fmean(known), sd, min(known), max(known))


def statistics_of(values: list[float]) -> dict[str, float]:
    """What each statistic a team may compute gives over ``values``, by name: count, mean,
    minimum, maximum, sample SD (stdev) and population SD (pstdev), then the variances
    (variance, pvariance: an SD with its square root left out). Floats, to tell a cell's
    statistic by its value."""
    n = len(values)
    out = {"count": float(n)}
    if values:
        mean = math.fsum(values) / n
        out["mean"] = mean
        out["minimum"], out["maximum"] = min(values), max(values)
        if n > 1:
            ss = math.fsum((v - mean) ** 2 for v in values)
            out["stdev"] = math.sqrt(ss / (n - 1))
            out["pstdev"] = math.sqrt(ss / n)
            out["variance"], out["pvariance"] = ss / (n - 1), ss / n
    return out


def field_log_stats(launches: list[Launch] | None = None) -> dict[str, ColumnStats]:
    launches = read_field_log() if launches is None else launches
    return {k: column_stats([ln.values[k] for ln in launches]) for k, _, _ in COLUMNS}
