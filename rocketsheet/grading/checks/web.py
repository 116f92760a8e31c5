"""Web Numerical part (method 4, Figure 31): the same table checks as the numerical part, over
Figure 31's scheme (mass falling during the burn, density falling with altitude)."""

from __future__ import annotations

import dataclasses

import numpy as np

from ...model import solver
from ...sheets import layout
from .. import rubric
from ..report import fmt
from .common import given_as_input, read_inputs
from .numerical import _Numerical, find_sheet_table

PART = "web"
TITLE = "Web Numerical"
COLUMNS = (("time", "time_s", "s", "Time"), ("thrust", "thrust_n", "N", "Thrust"),
           ("mass", "mass_kg", "kg", "Mass"), ("rho", "air_density_kgm3", "kg/m^3",
                                               "Air density"),
           ("drag", "drag_n", "N", "Drag"), ("net", "net_force_n", "N", "Net force"),
           ("acc", "acceleration_mps2", "m/s^2", "Acceleration"),
           ("speed", "speed_mps", "m/s", "Velocity"), ("alt", "altitude_m", "m", "Altitude"))


@dataclasses.dataclass
class _WebResult:
    r: object
    first_negative_row: int

    def __getattr__(self, k):
        return getattr(self.r, k)


class _Web(_Numerical):
    kind = "web"
    part = PART
    title = TITLE
    columns = COLUMNS
    weights = rubric.WEB_CHECKS
    SUMMARY = (("apogee", "apogee_m", "m", "Apogee", "alt"),
               ("apogee_time", "apogee_time_s", "s", "Time of apogee", "time"),
               ("max_speed", "max_speed_mps", "m/s", "Max velocity", "speed"))
    NAMES = {"apogee": "Apogee_Web", "apogee_time": "ApogeeTime_Web",
             "max_speed": "MaxSpeed_Web"}

    def inputs(self):
        p, found, missing = read_inputs(self.ctx, self.sheet, layout.WEB_NUMERICAL, self.base,
                                        needed=("total_impulse_ns", "burn_time_s",
                                                "rest_mass_kg", "propellant_mass_kg",
                                                "diameter_m", "drag_coefficient",
                                                "air_density_kgm3", "g_mps2", "dt_s"))
        self.found = found
        return None, p, missing

    def input_checks(self, si, p, missing):
        sd = self.ctx.wb.sheets[self.t.sheet]
        if not any((r, c) in sd.formulas for r in self.t.rows[1:]
                   for c in self.t.columns.values()):
            self.add("inputs", f"{TITLE}: inputs", self.sheet, None, None, None, False,
                     "no formula of the table reads the inputs yet: not programmed yet.")
        elif missing or p is None:
            self.add("inputs", f"{TITLE}: inputs", self.sheet, None, None, None, False,
                     f"could not read {', '.join(missing)} on sheet {self.sheet!r}; the "
                     "assignment's values were used.")
        else:
            self.add("inputs", f"{TITLE}: inputs", self.sheet, None, None, None, True,
                     "inputs read")

    def parameter_checks(self, si, p):
        L = layout.WEB_NUMERICAL
        values = {"launch_mass_kg": p.launch_mass_kg, "burnout_mass_kg": p.burnout_mass_kg,
                  "area_m2": p.area_m2, "thrust_n": p.thrust_n,
                  "mass_decrement_kgps": p.propellant_mass_kg / p.burn_time_s}
        out = []
        for c in L.results():
            f = self.found.get(c.key)
            if c.result in values and f is not None and not given_as_input(L, c, self.found) \
                    and self.ctx.is_formula(f):
                chk = self.ctx.check_value(PART, TITLE, c.label.rstrip(":"), f,
                                           values[c.result], c.unit,
                                           weight=self.weights["parameters"])
                out.append((c.key, None, chk))
        return out

    def reference(self, p, rows):
        r = solver.web_numerical(p, rows)
        neg = np.flatnonzero(r.speed_mps < 0)
        return _WebResult(r, int(neg[0]) if neg.size else -1)

    def summary_cells(self):
        out = super().summary_cells()
        return out


def check(ctx, base) -> None:
    rep = ctx.report
    W = rubric.WEB_CHECKS
    sheet, t = find_sheet_table(ctx, "web", ("Apogee_Web", "Web_Deltat"),
                                ("web", "method 4", "simulator"), ())
    if t is not None and "height" in t.columns and "alt" not in t.columns:
        for d in (t.columns, t.units, t.headers, t.shapes, t.rep):
            if "height" in d:
                d["alt"] = d.pop("height")
    if t is None or "alt" not in t.columns:
        where = f"on sheet {sheet!r}" if sheet else "on any sheet"
        first = True
        for key, w in W.items():
            c = rep.add(f"{TITLE}: {key.replace('_', ' ')}", sheet, None, None, None, False,
                        f"no Figure 31 time-step table found {where}: looked for rows whose "
                        "formulas repeat down their columns and a header row with Time, "
                        "Velocity and Altitude." if first else
                        "not checked: no time-step table.", category=PART, part=PART, weight=w)
            c.downstream = not first
            first = False
        return
    _Web(ctx, base, sheet, t).run()


__all__ = ["check", "fmt"]
