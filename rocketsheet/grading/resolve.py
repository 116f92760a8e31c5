"""A table's roles (:mod:`.roles`) as the reference solver's inputs, in SI.

What the program alone leaves open is decided here, and each decision is recorded:

* the factors of the drag beside V² are Cd, rho and the area (or a k = 1/2 rho Cd A cell):
  which is which only labels and values tell, and for the reference only their product
  matters, so a wrong tie-break cannot change a verdict;
* the summands of the launch mass are the rest mass and the payload (the larger is the rest
  mass unless the labels say otherwise); Figure 31's starting mass adds the propellant too;
* units: a conversion the sheet applies (grams / 1000) is the unit of the typed number; a
  sheet in consistent imperial units (g near 32.17 ft/s²) has every input in slug, ft, lbf;
  a number in a unit its cell is not used in (21 g of propellant in a kilogram cell, a 5.1 cm
  diameter in a metre cell) is a mistake named by the input check, and the reference is run
  on the value meant.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..errors import InvalidInputs
from ..model.units import KG_PER_SLUG, KGM3_PER_SLUGFT3, M_PER_FT, N_PER_LBF
from .locate import normalise
from .vocabulary import names

#: SI per imperial unit of each kind of input (slug, ft, lbf, slug/ft^3)
SLUG_KG, FT_M, LBF_N, SLUG_FT3 = KG_PER_SLUG, M_PER_FT, N_PER_LBF, KGM3_PER_SLUGFT3
#: g in ft/s^2 (9.81 m/s^2 is 32.17 ft/s^2): a sheet in consistent imperial units
G_FT_PER_S2 = (31.0, 33.5)


def g_in_feet(v) -> bool:
    """Whether a value of g is in ft/s^2."""
    return G_FT_PER_S2[0] < abs(v) < G_FT_PER_S2[1]


#: SI per unit of each column of a table in imperial units
IMPERIAL_COLUMNS = {"thrust": LBF_N, "mass": SLUG_KG, "drag": LBF_N, "net": LBF_N,
                    "acc": FT_M, "speed": FT_M, "height": FT_M, "alt": FT_M, "time": 1.0,
                    "rho": SLUG_FT3}
#: how far an input may be from the assignment's value before a warning (fraction)
PLAUSIBLE = 0.15
#: the scale heights H of rho0 exp(-y/H) an atmosphere has, m: Figure 31's tool uses 9500 m,
#: the standard atmosphere's is about 8.4 km; one outside these is a slip (950 for 9500)
SCALE_HEIGHT_M = (5000.0, 15000.0)
#: the air densities of a launch site, kg/m^3: sea level's 1.225, about 0.9 at 3000 m, 1.4 on
#: a cold day; one outside these is no air density at any site
AIR_DENSITY_KGM3 = (0.5, 1.6)
#: 0 degrees Celsius in kelvin
ZERO_C_K = 273.15
#: the units a number may have been typed in by mistake: role -> (unit, factor)
UNIT_SLIPS = {"diameter": (("cm", 100.0), ("mm", 1000.0)), "radius": (("cm", 100.0),),
              "mp": (("g", 1000.0),), "m0": (("g", 1000.0),), "mb": (("g", 1000.0),),
              "rest": (("g", 1000.0),), "payload": (("g", 1000.0),),
              "dt": (("ms", 1000.0),), "burn_time": (("ms", 1000.0),)}
ROLE_NAMES = {"dt": "Δt", "burn_time": "Burn time", "impulse": "Impulse", "cd": "Cd",
              "rho": "Air density", "diameter": "Diameter", "radius": "Radius", "area": "Area",
              "mp": "Propellant mass", "g": "g", "m0": "Launch mass", "mb": "Burnout mass",
              "rest": "Rocket mass", "payload": "Payload", "thrust": "Thrust", "k": "k",
              "casing": "Engine casing", "scale_height": "Scale height"}


@dataclass
class Reading:
    """The reference's inputs as a table's roles give them."""

    values: dict = field(default_factory=dict)      #: Inputs field -> SI value
    cells: dict = field(default_factory=dict)       #: role key -> [Role]
    decided: dict = field(default_factory=dict)     #: role key -> how ("label", "tie-break")
    slips: list = field(default_factory=list)       #: (Role, unit, factor)
    missing: list = field(default_factory=list)     #: what no cell gave
    imperial: bool = False
    #: the launch mass adds the propellant cell itself (Figure 31's starting mass)
    shared_mp: bool = False
    #: (role key, the Role kept, a Role of another value the table also reads in that role)
    conflicts: list = field(default_factory=list)

    def inputs(self, base):
        """The Inputs (base's values for what the sheet does not hold), or None."""
        try:
            return base.replace(**self.values)
        except InvalidInputs:
            return None


def _words(role) -> str:
    return normalise(role.label)[0] if role.label else ""


def _drag_factors(lst, reading: Reading) -> None:
    """Cd, rho and the area (or k) among the factors of the drag."""
    left = list(lst)
    chosen: dict = {}
    for key in ("k", "area", "rho", "cd", "diameter"):
        for r in left:
            if names(key, _words(r)) and key not in chosen:
                chosen[key] = r
                reading.decided[key] = "label"
        left = [r for r in left if r not in chosen.values()]
    for r in list(left):
        v = abs(r.si)
        guess = None
        if v < 0.05:
            guess = "area" if v > 1e-4 or "k" in chosen else "k"
        elif "rho" not in chosen and "cd" not in chosen:
            guess = "rho" if abs(v - 1.22) < abs(v - 0.95) else "cd"
        elif "rho" not in chosen:
            guess = "rho"
        elif "cd" not in chosen:
            guess = "cd"
        if guess and guess not in chosen:
            chosen[guess] = r
            reading.decided[guess] = "tie-break"
            left.remove(r)
    for key, r in chosen.items():
        r.key = key
        reading.cells.setdefault(key, []).append(r)


def read(roles, base, kind: str = "numerical") -> Reading:
    """The reference's inputs from the roles of one table (``kind``: numerical or web)."""
    rd = Reading()
    f = roles.found
    for key in ("dt", "burn_time", "impulse", "thrust", "mp", "mb", "m0", "diameter",
                "radius", "g", "cd", "rho", "area", "k", "scale_height"):
        if f.get(key):
            rd.cells[key] = list(f[key])
    _burn_time_not_dt(rd)
    _one_burn_time(rd)
    _one_thrust(rd)
    if f.get("drag_factor"):
        _drag_factors(f["drag_factor"], rd)
    parts = list(f.get("m0_part") or [])
    if parts and "m0" not in rd.cells:
        mp_cells = {r.cell for r in f.get("mp") or ()}
        rest = [r for r in parts if r.cell not in mp_cells]
        if kind == "web" or len(rest) > 2:
            # Figure 31's starting mass: dry mass + casing + the propellant (its own role),
            # or a rest mass that holds it all (+ a payload)
            rd.shared_mp = len(rest) < len(parts)
            if kind == "web" and not rd.shared_mp and f.get("mp") and \
                    any(names("casing", _words(r)) for r in rest):
                # dry mass + casing without the propellant: Figure 31's starting mass holds
                # it; the starting mass cell is checked (and its slip named) on its own
                rd.shared_mp = True
            key = "dry" if rd.shared_mp else "rest"
            for r in rest:
                r.key = key
            rd.cells[key] = rest
        else:
            pay = [r for r in rest if names("payload", _words(r))]
            if not pay and len(rest) == 2:
                pay = [min(rest, key=lambda r: abs(r.si))]
                rd.decided["payload"] = "tie-break"
            rest_only = [r for r in rest if r not in pay]
            for r in rest_only:
                r.key = "rest"
            for r in pay:
                r.key = "payload"
            rd.cells["rest"], rd.cells["payload"] = rest_only, pay
    rd.imperial = any(g_in_feet(r.si) for r in rd.cells.get("g", ()))
    _units(rd, base)
    _values(rd, base)
    return rd


def _units(rd: Reading, base) -> None:
    """Each role's SI factor: the sheet's own conversion, imperial units, or a slip."""
    for key, lst in rd.cells.items():
        for r in lst:
            if r.unit == "g|mm|ms":
                r.unit = {"dt": "ms", "burn_time": "ms", "diameter": "mm", "radius": "mm"}.get(
                    key, "g")
            if rd.imperial and r.factor == 1.0:
                r.factor, r.unit = _imperial(key)
    for key, lst in rd.cells.items():
        assigned = _assigned(base, key)
        if not assigned or rd.imperial:
            continue
        for r in lst:
            for unit, factor in UNIT_SLIPS.get(key, ()):
                if r.factor == 1.0 and abs(r.si / (assigned * factor) - 1) < 0.3:
                    rd.slips.append((r, unit, factor))
                    r.factor = 1.0 / factor        # grade with the value meant
                    break


def _imperial(key):
    if key in ("m0", "mb", "mp", "rest", "payload", "casing", "dry"):
        return SLUG_KG, "slug"
    if key in ("diameter", "radius", "g", "scale_height"):
        return FT_M, "ft" if key != "g" else "ft/s^2"
    if key == "area":
        return FT_M ** 2, "ft^2"
    if key in ("impulse",):
        return LBF_N, "lbf s"
    if key == "thrust":
        return LBF_N, "lbf"
    if key == "rho":
        return SLUG_FT3, "slug/ft^3"
    if key == "k":
        return SLUG_FT3 * FT_M ** 2, "slug/ft"
    return 1.0, ""


def _assigned(base, key):
    return {"diameter": base.diameter_m, "radius": base.diameter_m / 2,
            "mp": base.propellant_mass_kg, "m0": base.launch_mass_kg,
            "mb": base.burnout_mass_kg, "rest": base.rest_mass_kg,
            "payload": base.payload_mass_kg, "dt": base.dt_s,
            "burn_time": base.burn_time_s}.get(key)


def _one_burn_time(rd: Reading) -> None:
    """One burn time where the table reads two typed times in that role with other values
    (its thrust compares the time with the delay time, say, while the thrust is the impulse
    over the burn time): the one labelled as the burn time is kept, the other is a conflict
    the report names. Two cells of one value are one burn time."""
    lst = rd.cells.get("burn_time") or []
    cells = {r.cell for r in lst}
    if len(lst) < 2 or len(cells) < 2 or None in cells:
        return
    named = [r for r in lst if names("burn_time", _words(r))]
    keep = named[0] if len(named) == 1 else lst[-1]
    rd.cells["burn_time"] = [keep]
    for r in lst:
        if r is not keep and abs(r.si - keep.si) > 1e-9 * max(1.0, abs(keep.si)):
            rd.conflicts.append(("burn_time", keep, r))


def _burn_time_not_dt(rd: Reading) -> None:
    """A burn time read from the time step's own cell (a mass decrement mp / dt) beside the
    burn time the thrust uses: that one is kept, and the time step read as the burn time is
    a conflict the report names."""
    lst = rd.cells.get("burn_time") or []
    dts = {r.cell for r in rd.cells.get("dt") or () if r.cell is not None}
    wrong = [r for r in lst if r.cell in dts]
    keep = [r for r in lst if r.cell not in dts]
    if wrong and (keep or rd.cells.get("impulse") and rd.cells.get("thrust")):
        # (with no other burn time, the thrust's and the impulse's cells give it: I / T)
        if keep:
            rd.cells["burn_time"] = keep
        else:
            del rd.cells["burn_time"]
        rd.conflicts.append(("burn_time_dt", keep[0] if keep else None, wrong[0]))


def _one_thrust(rd: Reading) -> None:
    """One thrust where the table reads two typed numbers in that role, one of them the
    impulse cell (a thrust column over the impulse while the burn time is I / T over the
    thrust cell): the other is kept, and the impulse read as the thrust is a conflict the
    report names."""
    lst = rd.cells.get("thrust") or []
    imp = {r.cell for r in rd.cells.get("impulse") or () if r.cell is not None}
    keep = [r for r in lst if r.cell is not None and r.cell not in imp]
    other = [r for r in lst if r.cell is not None and r.cell in imp]
    if len(keep) != 1 or not other or abs(other[0].si - keep[0].si) <= 1e-9 * abs(keep[0].si):
        return
    rd.cells["thrust"] = keep
    rd.conflicts.append(("thrust", keep[0], other[0]))


def _sum(rd, key):
    lst = rd.cells.get(key)
    return sum(r.si for r in lst) if lst else None


def _values(rd: Reading, base) -> None:
    ch = {}
    m0 = _sum(rd, "m0")
    rest, pay = _sum(rd, "rest"), _sum(rd, "payload")
    dry = _sum(rd, "dry")
    if dry is not None:
        rest = dry + ((_sum(rd, "mp") or 0.0) if rd.shared_mp else 0.0)
    if rest is not None:
        ch["rest_mass_kg"], ch["payload_mass_kg"] = rest, pay or 0.0
    elif m0 is not None:
        ch["rest_mass_kg"], ch["payload_mass_kg"] = m0, 0.0
    launch = ch["rest_mass_kg"] + ch["payload_mass_kg"] if ch else None
    mp, mb = _sum(rd, "mp"), _sum(rd, "mb")
    if mp is not None:
        ch["propellant_mass_kg"] = mp
    elif mb is not None and launch:
        ch["propellant_mass_kg"] = launch - mb
    d, r, a, k = (_sum(rd, x) for x in ("diameter", "radius", "area", "k"))
    cd, rho = _sum(rd, "cd"), _sum(rd, "rho")
    if cd is not None:
        ch["drag_coefficient"] = abs(cd)
    if rho is not None:
        ch["air_density_kgm3"] = abs(rho)
    if d is not None:
        ch["diameter_m"] = abs(d)
    elif r is not None:
        ch["diameter_m"] = 2 * abs(r)
    elif a is not None and a > 0:
        ch["diameter_m"] = 2 * math.sqrt(a / math.pi)
    elif k is not None and k > 0:
        c = ch.get("drag_coefficient", 1.0)
        rh = ch.get("air_density_kgm3", 1.0)
        ch["drag_coefficient"], ch["air_density_kgm3"] = c, rh
        ch["diameter_m"] = 2 * math.sqrt(k / (0.5 * c * rh) / math.pi)
    g = _sum(rd, "g")
    if g is not None:
        ch["g_mps2"] = abs(g)
    for key, param in (("dt", "dt_s"), ("burn_time", "burn_time_s"),
                       ("impulse", "total_impulse_ns"), ("scale_height", "density_scale_height_m")):
        v = _sum(rd, key)
        if v is not None:
            ch[param] = v
    thrust = _sum(rd, "thrust")
    if "total_impulse_ns" not in ch and thrust and "burn_time_s" in ch:
        ch["total_impulse_ns"] = thrust * ch["burn_time_s"]
    if "burn_time_s" not in ch and thrust and "total_impulse_ns" in ch:
        ch["burn_time_s"] = ch["total_impulse_ns"] / thrust
    needed = {"total_impulse_ns": "the impulse (or the thrust)", "burn_time_s": "the burn time",
              "rest_mass_kg": "the launch mass", "propellant_mass_kg":
              "the propellant or burnout mass", "dt_s": "the time step Δt", "g_mps2": "g",
              "diameter_m": "the diameter (or the area)", "drag_coefficient": "Cd",
              "air_density_kgm3": "the air density ρ"}
    rd.missing = [text for key, text in needed.items() if key not in ch]
    rd.values = ch


def cutoff_problems(rd: Reading) -> list:
    """(Role, message) of a thrust cut-off that compares the time with another number than
    the burn time: a second typed time (the delay time), or the impulse itself, with which
    the engine burns on to the end of the table."""
    from ..engine.address import cell_name
    from .report import fmt
    imp = {r.cell for r in rd.cells.get("impulse") or () if r.cell is not None}

    def what(r):
        return f"{cell_name(*r.cell)} ({r.label + ', ' if r.label else ''}{fmt(r.raw)})"
    out = []
    for key, keep, other in rd.conflicts:
        if key == "burn_time_dt":
            bt = f" {cell_name(*keep.cell)} ({fmt(keep.raw)} s)" if keep else " (I / T)"
            out.append((other, f"The mass decrement divides the propellant by the time step "
                        f"dt, {what(other)}, instead of the burn time{bt}: all of it is gone "
                        "after the first step; the decrement is mp / burn time."))
            continue
        if key == "thrust":
            out.append((other, f"The thrust column reads {what(other)}, the impulse, where "
                        f"the thrust {cell_name(*keep.cell)} ({fmt(keep.raw)} N) belongs: "
                        "the engine's thrust is the impulse over the burn time, not the "
                        "impulse itself."))
            continue
        out.append((other, f"The thrust compares the time with {what(other)}"
                    + (", the impulse," if other.cell in imp else "")
                    + f" while the burn time the impulse is spread over is "
                    f"{cell_name(*keep.cell)} ({fmt(keep.raw)} s): the engine burns "
                    f"{fmt(keep.raw)} s; compare the time with the burn time."))
    for r in rd.cells.get("burn_time") or ():
        if r.cell in imp:
            out.append((r, f"The thrust compares the time with {what(r)}, the impulse, not "
                        "the burn time: the thrust cut-off never comes within the flight, so "
                        "the engine burns to the end of the table; compare the time with the "
                        "burn time."))
    return out


def density_problems(rd: Reading, program) -> list:
    """(Role, message) of an air density no launch site has (kg/m^3, in SI sheets): one
    computed as p/(R T) with the temperature in degrees Celsius is named so, where T + 273.15
    gives an air density."""
    from ..engine.address import cell_name
    from .report import fmt, is_num
    out = []
    lo, hi = AIR_DENSITY_KGM3
    for r in [] if rd.imperial else rd.cells.get("rho") or ():
        rho = r.si
        if not is_num(rho) or lo <= rho <= hi:
            continue
        where = f" ({cell_name(*r.cell)})" if r.cell else ""
        msg = _celsius_gas_law(program, r.cell, rho) or (
            f"The air density{where} is {fmt(rho, 'kg/m^3')}: no launch site has that "
            f"(sea level {fmt(1.225, 'kg/m^3')}), so the drag is "
            f"{fmt(rho / 1.225)} times what it is.")
        out.append((r, msg))
    return out


def celsius_gas_law(program, results) -> str:
    """Where no air density was found: a density the results read computed as p/(R T) with
    T a typed temperature in degrees Celsius (no air density, 19 times sea level's), in
    words; else ""."""
    from .report import is_num
    lo, hi = AIR_DENSITY_KGM3
    for x in sorted(program.precedents(list(results))):
        v = program.value(x)
        if program.is_formula(x) and is_num(v) and not lo <= v <= hi:
            msg = _celsius_gas_law(program, x, float(v))
            if msg:
                return msg
    return ""


def _celsius_gas_law(program, x, rho) -> str:
    """Why formula cell ``x``, an air density of ``rho`` kg/m^3, is none: it divides by a
    temperature in degrees Celsius (-60 to 60), with which T + 273.15 gives an air density;
    in words, else ""."""
    from ..engine.address import cell_name
    from . import trees as T
    from .report import fmt, is_num
    lo, hi = AIR_DENSITY_KGM3
    tree = program.tree(x) if x is not None and program.is_formula(x) else None
    for f in T.factors(tree)[1] if tree is not None else ():
        y = T.cell_of(f) if T.is_cell(f) else None
        v = program.value(y) if y is not None else None
        if is_num(v) and -60.0 <= v <= 60.0 and lo <= rho * v / (v + ZERO_C_K) <= hi:
            return (f"The air density p/(R T) ({cell_name(*x)}) is {fmt(rho, 'kg/m^3')}: its "
                    f"temperature {cell_name(*y)} ({fmt(float(v))}) is in degrees Celsius; "
                    f"the gas law needs kelvin, T + 273.15 = {fmt(v + ZERO_C_K, 'K')}, "
                    f"which gives {fmt(rho * v / (v + ZERO_C_K), 'kg/m^3')}.")
    return ""


def radius_problems(rd: Reading) -> list:
    """(Role, message) of a cell labelled as the diameter that the area formula squares as
    the radius (PI() d^2): the frontal area comes out four times too large."""
    from ..engine.address import cell_name
    from .locate import normalise
    from .report import fmt
    from .vocabulary import names
    out = []
    for r in rd.cells.get("radius") or ():
        lab = normalise(r.label or "")[0]
        if r.cell is not None and lab and names("diameter", lab) and not names("radius", lab):
            out.append((r, f"{r.label} ({cell_name(*r.cell)}, {fmt(r.raw)}) is the diameter, "
                        "but the area squares it as the radius, PI() r^2: the frontal area "
                        "and the drag are 4 times too large; the area is PI() (D/2)^2."))
    return out
