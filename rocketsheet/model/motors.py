"""RASP ``.eng`` thrust-curve files, the format of thrustcurve.org and OpenRocket.

A file holds comment lines (``;`` to the end of a line), one header line::

    NAME DIAMETER_mm LENGTH_mm DELAYS PROPELLANT_kg TOTAL_kg MAKER

and then one ``time_s thrust_n`` pair per line, times increasing, the last thrust 0. The curve
starts at (0 s, 0 N), which RASP leaves implicit; we add that point when the first time is
above 0. Between points the thrust is linear in time (OpenRocket and RASP interpolate so).

Every problem in a file is a :class:`MotorFileError` naming the file and the line. This module
imports NumPy only, and reads no user's file: xlsx.textfile reads one and hands its text to
:func:`parse_eng`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from importlib import resources
from pathlib import Path

import numpy as np

from ..errors import MotorFileError

#: A curve with more points than this is refused.
MAX_POINTS = 10_000


@dataclass(frozen=True)
class Motor:
    """One motor: the header of its ``.eng`` file and its thrust curve, SI units.

    ``time_s`` and ``thrust_n`` start with the point (0, 0) and end with thrust 0.
    """

    name: str                   #: designation, e.g. "D12"
    diameter_mm: float          #: casing diameter, mm (as the file gives it)
    length_mm: float            #: casing length, mm
    delays: str                 #: ejection delays, s, e.g. "0-3-5-7" ("P" plugged)
    propellant_mass_kg: float   #: propellant mass, kg
    total_mass_kg: float        #: loaded motor mass, kg
    maker: str                  #: manufacturer
    time_s: tuple[float, ...]   #: curve times, s, from 0
    thrust_n: tuple[float, ...]  #: thrust at those times, N
    comments: tuple[str, ...] = field(default=(), compare=False)  #: the file's comment lines
    source: str = field(default="", compare=False)  #: file or preset it came from

    @property
    def times(self) -> np.ndarray:
        return np.asarray(self.time_s, dtype=float)

    @property
    def thrusts(self) -> np.ndarray:
        return np.asarray(self.thrust_n, dtype=float)

    @property
    def cumulative_impulse_ns(self) -> np.ndarray:
        """Impulse delivered by each curve time, N*s: the trapezoid rule, exact for the linear
        interpolation between points. J(0) = 0; J(i) = J(i-1) + (t(i)-t(i-1))*(F(i)+F(i-1))/2."""
        t, f = self.times, self.thrusts
        steps = (t[1:] - t[:-1]) * (f[1:] + f[:-1]) / 2
        out = np.zeros(len(t))
        # a running sum in the order a spreadsheet column adds it, row by row
        acc = 0.0
        for i, s in enumerate(steps.tolist(), start=1):
            acc = acc + s
            out[i] = acc
        return out

    @property
    def total_impulse_ns(self) -> float:
        """Total impulse, N*s: the integral of the interpolated curve."""
        return float(self.cumulative_impulse_ns[-1])

    @property
    def burn_time_s(self) -> float:
        """Time of the curve's last point (thrust 0), s."""
        return float(self.time_s[-1])

    @property
    def peak_thrust_n(self) -> float:
        return float(max(self.thrust_n))

    def segment(self, t_s) -> np.ndarray:
        """Index i of the curve point at or before each time (the spreadsheet's
        MATCH(t, times, 1) - 1), clipped to the curve."""
        i = np.searchsorted(self.times, np.asarray(t_s, dtype=float), side="right") - 1
        return np.clip(i, 0, len(self.time_s) - 2)

    def thrust_at(self, t_s) -> np.ndarray:
        """Thrust at times ``t_s``, N: linear between points, 0 at and after the burn time.

        F(t) = F(i) + (t - t(i)) * (F(i+1) - F(i)) / (t(i+1) - t(i)), the formula of the sheet.
        """
        t = np.asarray(t_s, dtype=float)
        i = self.segment(t)
        ts, fs = self.times, self.thrusts
        f = fs[i] + (t - ts[i]) * (fs[i + 1] - fs[i]) / (ts[i + 1] - ts[i])
        return np.where(t >= self.burn_time_s, 0.0, np.where(t < 0, 0.0, f))

    def impulse_at(self, t_s) -> np.ndarray:
        """Impulse delivered by times ``t_s``, N*s: J(i) + (t - t(i)) * (F(i) + F(t)) / 2,
        the total impulse at and after the burn time."""
        t = np.asarray(t_s, dtype=float)
        i = self.segment(t)
        f = self.thrust_at(t)
        j = self.cumulative_impulse_ns[i] + (t - self.times[i]) * (self.thrusts[i] + f) / 2
        return np.where(t >= self.burn_time_s, self.total_impulse_ns, np.where(t < 0, 0.0, j))

    def scaled(self, impulse_factor: float = 1.0, burn_time_s: float | None = None) -> "Motor":
        """The same curve shape stretched in time to ``burn_time_s`` and scaled in thrust so
        that its impulse is ``impulse_factor`` times this one's."""
        c = 1.0 if burn_time_s is None else burn_time_s / self.burn_time_s
        return replace(self, time_s=tuple(float(t * c) for t in self.time_s),
                       thrust_n=tuple(float(f * impulse_factor / c) for f in self.thrust_n))

    def describe(self) -> str:
        return (f"{self.maker} {self.name}: {self.total_impulse_ns:.3f} N*s in "
                f"{self.burn_time_s:g} s, peak {self.peak_thrust_n:g} N, propellant "
                f"{self.propellant_mass_kg * 1000:g} g ({len(self.time_s)} points)")


#: The physical range of a thrust curve's points: no motor burns longer or pushes harder, or
#: burns shorter (the methods divide by the burn time).
MAX_TIME_S, MAX_THRUST_N, MIN_BURN_S = 1000.0, 1e7, 1e-3


def _number(text: str, where: str, what: str) -> float:
    try:
        v = float(text)
    except ValueError:
        raise MotorFileError(f"{where}: {what} must be a number, not {text[:20]!r}") from None
    if not math.isfinite(v):
        raise MotorFileError(f"{where}: {what} must be a finite number, not {text[:20]!r}")
    return v


def parse_eng(text: str, source: str = "<text>") -> Motor:
    """One motor from the text of a RASP ``.eng`` file. A file with several motors is refused
    (name the one you mean in a file of its own)."""
    header: list[str] | None = None
    comments: list[str] = []
    times: list[float] = []
    thrusts: list[float] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        where = f"{source}:{number}"
        body, _, comment = raw.partition(";")
        if _:
            comments.append(comment.strip())
        words = body.split()
        if not words:
            continue
        if header is None:
            if len(words) < 7:
                raise MotorFileError(
                    f"{where}: the header needs 7 fields (name, diameter mm, length mm, delays, "
                    f"propellant kg, total kg, maker), found {len(words)}")
            header = words[:6] + [" ".join(words[6:])]
            diameter = _number(header[1], where, "the diameter (mm)")
            length = _number(header[2], where, "the length (mm)")
            propellant = _number(header[4], where, "the propellant mass (kg)")
            total = _number(header[5], where, "the total mass (kg)")
            if diameter <= 0 or length <= 0:
                raise MotorFileError(f"{where}: the diameter and length must be > 0 mm")
            if not 0 < propellant <= total:
                raise MotorFileError(f"{where}: the propellant mass {propellant:g} kg must be "
                                     f"> 0 and at most the total mass {total:g} kg")
            continue
        if len(words) != 2:
            if len(words) >= 7 and times:
                raise MotorFileError(f"{where}: a second motor starts here; give a file with "
                                     "one motor")
            raise MotorFileError(f"{where}: expected 'time thrust', found {len(words)} fields")
        t = _number(words[0], where, "the time (s)")
        f = _number(words[1], where, "the thrust (N)")
        if not (0 <= t <= MAX_TIME_S and 0 <= f <= MAX_THRUST_N):
            raise MotorFileError(f"{where}: the time must be from 0 to {MAX_TIME_S:g} s and "
                                 f"the thrust from 0 to {MAX_THRUST_N:g} N (the physical range)")
        if times and t <= times[-1]:
            raise MotorFileError(f"{where}: time {t:g} s does not increase "
                                 f"(previous {times[-1]:g} s)")
        if not times and t == 0 and f != 0:
            raise MotorFileError(f"{where}: the curve must start at 0 N at time 0")
        times.append(t)
        thrusts.append(f)
        if len(times) > MAX_POINTS:
            raise MotorFileError(f"{where}: more than {MAX_POINTS} points")
    if header is None:
        raise MotorFileError(f"{source}: no header line (name, diameter, length, delays, "
                             "propellant, total mass, maker)")
    if not times:
        raise MotorFileError(f"{source}: no thrust points after the header")
    if thrusts[-1] != 0:
        raise MotorFileError(f"{source}: the last point has thrust {thrusts[-1]:g} N; a curve "
                             "must end at 0 N")
    if times[0] > 0:
        times.insert(0, 0.0)
        thrusts.insert(0, 0.0)
    if len(times) < 3 or max(thrusts) <= 0:
        raise MotorFileError(f"{source}: the curve has no thrust")
    if times[-1] < MIN_BURN_S:
        raise MotorFileError(f"{source}: the curve lasts {times[-1]:g} s; a burn lasts at least "
                             f"{MIN_BURN_S:g} s (the physical range)")
    return Motor(header[0], diameter, length, header[3], propellant, total, header[6],
                 tuple(times), tuple(thrusts), tuple(comments), source)


def _motor_folder():
    try:
        return resources.files("rocketsheet.templates") / "motors"
    except ModuleNotFoundError:  # a source checkout run without installing
        return Path(__file__).resolve().parents[2] / "templates" / "motors"


def list_motors() -> list[str]:
    """Names of the shipped thrust curves (``templates/motors/*.eng``)."""
    return sorted(p.name[:-4] for p in _motor_folder().iterdir() if p.name.endswith(".eng"))


def preset_motor(spec: str | Path) -> Motor:
    """A shipped thrust curve (templates/motors), named without ``.eng`` (any case)."""
    by_name = {n.lower(): n for n in list_motors()}
    name = by_name.get(str(spec).lower())
    if name is None:
        raise MotorFileError(f"no motor file or preset {str(spec)[:80]!r}; presets: "
                             f"{', '.join(list_motors())}")
    text = (_motor_folder() / f"{name}.eng").read_text(encoding="utf-8")
    return parse_eng(text, f"preset {name}")
