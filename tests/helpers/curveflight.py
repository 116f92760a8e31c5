"""The flight of Figure 23's rocket on a thrust curve, computed here row by row, independently of
rocketsheet (the curve read from the shipped .eng file as the tests read it)."""

from __future__ import annotations

import math
from bisect import bisect_right
from pathlib import Path

from conftest import eng_points

ROOT = Path(__file__).resolve().parents[2]
D12 = ROOT / "templates" / "motors" / "Estes_D12.eng"
#: Figure 23's rocket (REFERENCE.md) with the D12's propellant (its .eng header, 21.1 g)
ROCKET = dict(mo=0.235 + 0.011, mp=0.0211, d=0.051, rho=1.22, cd=0.95, g=9.81)


def curve(path=D12):
    """(0, 0), then every 'time thrust' line of the file, as this test reads it."""
    return eng_points(path)


def flight(t_pts, f_pts, dt, rows, *, impulse="exact", mo=ROCKET["mo"], mp=ROCKET["mp"],
           d=ROCKET["d"], rho=ROCKET["rho"], cd=ROCKET["cd"], g=ROCKET["g"]):
    """Row n at t = n dt: thrust interpolated on the curve (0 from its last time), the impulse
    delivered (the exact integral of the interpolated curve, or a running trapezoid over the
    rows), mass mo - mp J / I, drag -1/2 Cd rho A V(n-1)^2, net 0 while on the pad (H(n-1) <= 0
    and thrust <= m g), semi-implicit Euler. Returns the columns and the apogee."""
    cum = [0.0]
    for i in range(1, len(t_pts)):
        cum.append(cum[-1] + (t_pts[i] - t_pts[i - 1]) * (f_pts[i] + f_pts[i - 1]) / 2)
    total = cum[-1]
    area = math.pi * (d / 2) ** 2
    cols = {k: [] for k in ("thrust", "impulse", "mass", "drag", "net", "acc", "speed",
                            "height")}
    v = h = 0.0
    for n in range(rows):
        t = n * dt
        if t >= t_pts[-1]:
            thrust, j = 0.0, total
        else:
            i = bisect_right(t_pts, t) - 1
            thrust = f_pts[i] + (t - t_pts[i]) * (f_pts[i + 1] - f_pts[i]) / (
                t_pts[i + 1] - t_pts[i])
            j = cum[i] + (t - t_pts[i]) * (f_pts[i] + thrust) / 2
        if impulse == "steps":
            j = 0.0 if n == 0 else cols["impulse"][-1] + dt * (cols["thrust"][-1] + thrust) / 2
        m = mo - mp * j / total
        drag = -0.5 * cd * rho * area * v * v
        net = 0.0 if (h <= 0 and thrust <= m * g) else thrust - m * g + drag
        a = net / m
        if n:
            v = v + a * dt
            h = h + v * dt
        for k, x in zip(cols, (thrust, j, m, drag, net, a, v, h)):
            cols[k].append(x)
    return cols, max(cols["height"])


def apogee(t_pts, f_pts, dt=0.05, **kw):
    return flight(t_pts, f_pts, dt, int(8 / dt), **kw)[1]
