"""Web Numerical part (method 4, Figure 31): the same table checks as the numerical part, over
Figure 31's scheme (mass falling during the burn, density falling with altitude; a constant
density is a stated variant)."""

from __future__ import annotations

from ...model import solver
from ...model import variants as V
from .. import diagnose as M
from .. import rubric
from .numerical import no_table, pick
from .tablepart import TablePart

PART = "web"
TITLE = "Web Numerical"
COLUMNS = (("time", "time_s", "s", "Time"), ("thrust", "thrust_n", "N", "Thrust"),
           ("mass", "mass_kg", "kg", "Mass"), ("rho", "air_density_kgm3", "kg/m^3",
                                               "Air density"),
           ("drag", "drag_n", "N", "Drag"), ("net", "net_force_n", "N", "Net force"),
           ("acc", "acceleration_mps2", "m/s^2", "Acceleration"),
           ("speed", "speed_mps", "m/s", "Velocity"), ("alt", "altitude_m", "m", "Altitude"))


class _Flight:
    """Figure 31's result with the first row whose speed is negative."""

    def __init__(self, r):
        self.r = r
        import numpy as np
        neg = np.flatnonzero(r.speed_mps < 0)
        self.first_negative_row = int(neg[0]) if neg.size else -1

    def __getattr__(self, k):
        return getattr(self.r, k)


class Web(TablePart):
    kind = "web"
    part = PART
    title = TITLE
    columns = COLUMNS
    weights = rubric.WEB_CHECKS
    REFERENCE = V.WEB_REFERENCE
    SUMMARY = (("apogee", "apogee_m", "m", "Apogee", "alt"),
               ("apogee_time", "apogee_time_s", "s", "Time of apogee", "time"),
               ("max_speed", "max_speed_mps", "m/s", "Max velocity", "speed"))

    def __init__(self, ctx, base, table):
        super().__init__(ctx, base, table)
        table.cells["alt"] = table.cells.pop("height")

    def flight(self, p, rows, scheme=None):
        scheme = scheme or self.REFERENCE
        return _Flight(V.web_variant(p, rows or solver.web_numerical_rows_needed(p), scheme))

    def variants(self, p):
        yield "Figure 31's scheme with a constant air density", p, V.WebScheme(
            density="constant")

    def mistakes(self, p, rows):
        return M.web_mistakes(p, rows, self.scheme)


def check(ctx, base) -> None:
    t = pick(ctx.tables_found(), web=True)
    if t is None:
        no_table(ctx, PART, TITLE, rubric.WEB_CHECKS, columns=COLUMNS, what=
                 "no Figure 31 time-step table found on any sheet: looked for a velocity that "
                 "adds acceleration x Δt to itself row after row and an altitude that adds "
                 "velocity x Δt + 1/2 a Δt² (formulas, in any layout; typed or pasted numbers "
                 "are not a table).")
        return
    Web(ctx, base, t).run()
