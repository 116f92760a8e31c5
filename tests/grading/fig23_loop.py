"""Figure 23's scheme as a plain-Python loop, written from REFERENCE.md for tests to check the
grader against: thrust while t <= Bt (compared at 15 digits, as Excel), drag from the previous
row's speed, v += a dt, h += v dt."""

from __future__ import annotations

import math


def figure23_flight(p: dict, rows: int = 140):
    """(apogee m, time of apogee s) of a table of ``rows`` rows on the inputs ``p`` (the keys
    of tests/handmade.FIG23, SI)."""
    m0 = p["rest"] + p["payload"]
    mb = m0 - p["mp"]
    area = math.pi * (p["d"] / 2) ** 2
    thrust = p["impulse"] / p["bt"]
    t = v = h = 0.0
    best = (0.0, 0.0)
    for n in range(1, rows):
        t = t + p["dt"]
        f = thrust if t <= p["bt"] + 1e-12 else 0.0
        m = m0 if f > 0 else mb
        drag = -0.5 * p["cd"] * p["rho"] * area * v * v
        a = (f - m * p["g"] + drag) / m
        v = v + a * p["dt"]
        h = h + v * p["dt"]
        if h > best[0]:
            best = (h, round(n * p["dt"], 10))
    return best
