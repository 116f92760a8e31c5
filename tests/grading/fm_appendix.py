"""The appendix's closed form (Fehskens-Malewicki), written out for the tests to compare
with: the apogee yb + yc, in whatever consistent units its inputs are."""

from __future__ import annotations

import math


def appendix_apogee(mo, mp, impulse, bt, d, rho, cd, g) -> float:
    """yb + yc for launch mass mo, propellant mp, impulse, burn time bt, diameter d."""
    k = 0.5 * rho * cd * math.pi * d * d / 4
    m, mb, f = mo - mp / 2, mo - mp, impulse / bt
    q = math.sqrt(k * (f - m * g))
    vb = math.sqrt((f - m * g) / k) * math.tanh(bt / m * q)
    return m / k * math.log(math.cosh(bt / m * q)) + mb / (2 * k) * math.log(
        k * vb * vb / (mb * g) + 1)
