"""Part 2: the numerical method (Figures 23-26), in many team layouts.

A table is described by column keys; a layout maps (key, row n) to a cell; one set of
formula writers fills every layout, so each file differs in shape and style, not in the
meaning of its formulas (except where a file carries a stated variant or a mistake).
"""
import math

from . import physics
from .book import BLUE, BOLD, TITLE, GREY, RED, YELLOW, PALE_BLUE, col, cidx, ref, qsheet, xref

HEADERS = {
    "en": dict(step="n", t="Time (sec)", phase="Phase", thrust="Engine Thrust (N)",
               drag="Drag Force (N)", mass="Mass (kg)", weight="Weight (N)",
               net="Net Force (N)", a="Acceleration (m/sec^2)", v="Speed (m/s)",
               h="Apogee (meters)", h_ft="Apogee (Feet)", on="burning?"),
    "de": dict(step="n", t="Zeit (s)", phase="Phase", thrust="Schub (N)",
               drag="Luftwiderstand (N)", mass="Masse (kg)", weight="Gewichtskraft (N)",
               net="Resultierende Kraft (N)", a="Beschleunigung (m/s²)",
               v="Geschwindigkeit (m/s)", h="Höhe (m)", h_ft="Höhe (ft)", on="brennt?"),
    "imperial": dict(step="n", t="Time (s)", phase="Phase", thrust="Thrust (lbf)",
                     drag="Drag (lbf)", mass="Mass (slug)", weight="Weight (lbf)",
                     net="Net force (lbf)", a="Acceleration (ft/s^2)", v="Velocity (ft/s)",
                     h="Altitude (ft)", h_ft="Altitude (m)", on="burning?"),
}


# ------------------------------------------------------------------ layouts
class Vertical:
    """One table: header row, then row n at top+1+n; columns left to right."""

    def __init__(self, ws, top, left, keys, first_data=None):
        self.ws, self.top, self.left, self.keys = ws, top, cidx(left), keys
        self.first = top + 1 if first_data is None else first_data

    def loc(self, key, n):
        return self.ws, self.left + self.keys.index(key), self.first + n

    def headers(self, n_rows):
        return [(self.ws, self.left + i, self.top, k, None) for i, k in enumerate(self.keys)]

    def ranges(self, key, n_rows):
        ws, c, r1 = self.loc(key, 0)
        return [(ws, c, r1, c, self.first + n_rows - 1)]


class Stacked:
    """A burn table (rows 0..nb) and below it a coast table (rows nb+1..)."""

    def __init__(self, ws, top, left, keys, nb, gap=3, coast_keys=None):
        self.ws, self.top, self.left, self.keys, self.nb, self.gap = ws, top, cidx(left), keys, nb, gap
        self.coast_keys = coast_keys or keys
        self.coast_top = top + 1 + (nb + 1) + gap

    def loc(self, key, n):
        if n <= self.nb:
            return self.ws, self.left + self.keys.index(key), self.top + 1 + n
        return self.ws, self.left + self.coast_keys.index(key), self.coast_top + 1 + (n - self.nb - 1)

    def headers(self, n_rows):
        out = [(self.ws, self.left + i, self.top, k, None) for i, k in enumerate(self.keys)]
        out += [(self.ws, self.left + i, self.coast_top, k, None) for i, k in enumerate(self.coast_keys)]
        return out

    def block_titles(self):
        return [(self.ws, self.left, self.top - 1, "burn"), (self.ws, self.left, self.coast_top - 1, "coast")]

    def ranges(self, key, n_rows):
        out = []
        _, c, r1 = self.loc(key, 0)
        _, _, r2 = self.loc(key, self.nb)
        out.append((self.ws, c, r1, c, r2))
        if key in self.coast_keys:
            _, c2, r3 = self.loc(key, self.nb + 1)
            _, _, r4 = self.loc(key, n_rows - 1)
            out.append((self.ws, c2, r3, c2, r4))
        return out


class SideBySide(Stacked):
    """The burn table on the left, the coast table to its right, both from the same top row."""

    def __init__(self, ws, top, left, keys, nb, gap_cols=1, coast_keys=None):
        super().__init__(ws, top, left, keys, nb, gap=0, coast_keys=coast_keys)
        self.coast_left = self.left + len(keys) + gap_cols
        self.coast_top = top

    def loc(self, key, n):
        if n <= self.nb:
            return self.ws, self.left + self.keys.index(key), self.top + 1 + n
        return self.ws, self.coast_left + self.coast_keys.index(key), self.top + 1 + (n - self.nb - 1)

    def headers(self, n_rows):
        out = [(self.ws, self.left + i, self.top, k, None) for i, k in enumerate(self.keys)]
        out += [(self.ws, self.coast_left + i, self.top, k, None) for i, k in enumerate(self.coast_keys)]
        return out

    def block_titles(self):
        return [(self.ws, self.left, self.top - 1, "burn"), (self.ws, self.coast_left, self.top - 1, "coast")]


class PerSheet:
    """Every column on its own sheet, in column B from row 2; column A repeats the time."""

    def __init__(self, sheets, keys, data_col=2, first=2):
        self.sheets, self.keys, self.c, self.first = sheets, keys, data_col, first

    def loc(self, key, n):
        return self.sheets[key], self.c, self.first + n

    def headers(self, n_rows):
        return [(self.sheets[k], self.c, self.first - 1, k, None) for k in self.keys]

    def ranges(self, key, n_rows):
        return [(self.sheets[key], self.c, self.first, self.c, self.first + n_rows - 1)]


class Transposed:
    """Time across a row: one row per quantity, column left+1+n for row n."""

    def __init__(self, ws, top, left, keys):
        self.ws, self.top, self.left, self.keys = ws, top, cidx(left), keys

    def loc(self, key, n):
        return self.ws, self.left + 1 + n, self.top + self.keys.index(key)

    def headers(self, n_rows):
        return [(self.ws, self.left, self.top + i, k, None) for i, k in enumerate(self.keys)]

    def ranges(self, key, n_rows):
        ws, c1, r = self.loc(key, 0)
        return [(ws, c1, r, c1 + n_rows - 1, r)]


def range_text(ws_from, rng, absolute=True):
    ws, c1, r1, c2, r2 = rng
    a = f"{ref(c1, r1, absolute)}:{ref(c2, r2, absolute)}"
    return a if ws is ws_from else f"{qsheet(ws.title)}!{a}"


# ------------------------------------------------------------------ inputs
IN_LABELS = {
    "en": dict(rest="Mass at rest (m)", payload="Altimeter + wires", launch="Launch Mass",
               prop="Propellant", after="Mass after Burnout", diam="Diameter", area="Area",
               rho="rho (air density)", g="Gravity Acceleration", cd="C (drag coefficient)",
               weight="weight -(m*g)", weight_after="Weight after burnout", dt="Deltat",
               impulse="Engine impulse", burn="Burn time", thrust="Thrust Force = Impulse/Burn Time",
               k="k = 1/2 rho Cd A"),
    "de": dict(rest="Masse in Ruhe (mit Motor)", payload="Höhenmesser + Draht", launch="Startmasse",
               prop="Treibstoff", after="Masse nach Brennschluss", diam="Durchmesser", area="Querschnittsfläche",
               rho="Luftdichte rho", g="Erdbeschleunigung g", cd="Widerstandsbeiwert Cd",
               weight="Gewichtskraft -(m*g)", weight_after="Gewichtskraft nach Brennschluss",
               dt="Zeitschritt dt", impulse="Gesamtimpuls", burn="Brenndauer",
               thrust="Schub = Impuls / Brenndauer", k="k = 1/2 rho Cd A"),
}


class NumInputs:
    """Values of the inputs as the solver needs them (SI or consistent imperial)."""

    def __init__(self, rest_mass=0.235, payload=0.011, prop_mass=0.021, diameter=0.051,
                 rho=1.22, g=9.81, cd=0.95, dt=0.05, impulse=17.0, burn_time=1.65,
                 launch_direct=None):
        self.rest_mass, self.payload, self.prop_mass = rest_mass, payload, prop_mass
        self.diameter, self.rho, self.g, self.cd = diameter, rho, g, cd
        self.dt, self.impulse, self.burn_time = dt, impulse, burn_time
        self.launch_direct = launch_direct

    @property
    def launch_mass(self):
        return self.launch_direct if self.launch_direct is not None else self.rest_mass + self.payload

    @property
    def area(self):
        return math.pi * (self.diameter / 2) ** 2

    @property
    def k(self):
        return 0.5 * self.cd * self.rho * self.area


def write_inputs(bk, ws, top, left, P, lang="en", names=None, units="SI", grams=False,
                 label_col=None, weights=True, k_cell=False, diam_as_radius=False,
                 mb_half=False, area_style="diam", part="numerical", rho_typed=None,
                 extra_note=None, typed_thrust=False, label_font=None):
    """The parameter block of Figure 23 (team style). Returns refs valid on ws."""
    L = IN_LABELS["de" if lang == "de" else "en"]
    cL, cV, cU = cidx(left), cidx(left) + 1, cidx(left) + 2
    r = top
    refs = {}
    imp = units == "imperial"
    u = dict(kg="slug" if imp else "kg", m="ft" if imp else "m", m2="ft^2" if imp else "m^2",
             rho="slug/ft^3" if imp else "kg/m^3", acc="ft/s^2" if imp else "m/sec^2",
             N="lbf" if imp else "Newtons", Ns="lbf-s" if imp else "N-s", none="no unit")
    if lang == "de":
        u.update(acc="m/s²", N="N", Ns="Ns", none="ohne Einheit", m2="m²", rho="kg/m³")

    def named(key, row):
        if names and key in names:
            bk.name(names[key], ws, cV, row)
            return names[key]
        return ref(cV, row)

    def line(key, label, value, unit, role=None, fmt=None):
        nonlocal r
        bk.put(ws, cL, r, label, font=label_font)
        if role is not None:
            bk.inp(ws, cV, r, f"{part}.{role}", value, unit, fmt=fmt)
        else:
            bk.put(ws, cV, r, value, fmt=fmt)
        bk.put(ws, cU, r, unit)
        refs[key] = named(key, r)
        r += 1

    if imp:
        line("rest_lb", "Weight at rest incl. engine (lb)", P.rest_lb, "lb", "rest_weight_lb")
        line("payload_lb", "Altimeter + wires (lb)", P.payload_lb, "lb", "payload_weight_lb")
        line("prop_lb", "Propellant (lb)", P.prop_lb, "lb", "propellant_weight_lb")
        line("g", "g", P.g, "ft/s^2", "g")
        line("launch", "Launch mass = lb / g", f"=({refs['rest_lb']}+{refs['payload_lb']})/{refs['g']}", "slug")
        line("prop", "Propellant mass = lb / g", f"={refs['prop_lb']}/{refs['g']}", "slug")
        line("after", "Mass after burnout", f"={refs['launch']}-{refs['prop']}", "slug")
        line("diam_in", "Diameter (in)", P.diam_in, "in", "diameter_in")
        line("diam", "Diameter (ft)", f"={refs['diam_in']}/12", "ft")
        line("area", "Area", f"=PI()*({refs['diam']}/2)^2", "ft^2")
        line("rho", "rho (air density)", P.rho, "slug/ft^3", "rho")
        line("cd", "C (drag coefficient)", P.cd, "no unit", "cd")
        line("dt", "Deltat", P.dt, "s", "dt")
        line("impulse", "Engine impulse", P.impulse, "lbf-s", "impulse")
        line("burn", "Burn time", P.burn_time, "s", "burn_time")
        line("thrust", "Thrust = Impulse / Burn time", f"={refs['impulse']}/{refs['burn']}", "lbf")
        return refs, r

    if grams:
        line("rest_g", L["rest"] + " (g)", round(P.rest_mass * 1000, 6), "g", "rest_mass_g")
        line("payload_g", L["payload"] + " (g)", round(P.payload * 1000, 6), "g", "payload_g")
        line("prop_g", L["prop"] + " (g)", round(P.prop_mass * 1000, 6), "g", "propellant_g")
        line("diam_cm", L["diam"] + " (cm)", round(P.diameter * 100, 6), "cm", "diameter_cm")
        line("launch", L["launch"], f"=({refs['rest_g']}+{refs['payload_g']})/1000", "kg")
        line("prop", L["prop"], f"={refs['prop_g']}/1000", "kg")
        line("after", L["after"], f"={refs['launch']}-{refs['prop']}", "kg")
        line("diam", L["diam"], f"={refs['diam_cm']}/100", "m")
    else:
        if P.launch_direct is None:
            line("rest", L["rest"], P.rest_mass, u["kg"], "rest_mass")
            line("payload", L["payload"], P.payload, u["kg"], "payload")
            line("launch", L["launch"], f"={refs['rest']}+{refs['payload']}", u["kg"])
        else:
            line("launch", L["launch"], P.launch_direct, u["kg"], "launch_mass")
        line("prop", L["prop"], P.prop_mass, u["kg"], "propellant_mass")
        if mb_half:
            line("after", L["after"], f"={refs['launch']}-{refs['prop']}/2", u["kg"])
        else:
            line("after", L["after"], f"={refs['launch']}-{refs['prop']}", u["kg"])
        if area_style == "diam":
            line("diam", L["diam"], P.diameter, u["m"], "diameter")
    if area_style == "diam":
        if diam_as_radius:
            line("area", L["area"], f"=PI()*{refs['diam']}^2", u["m2"])
        else:
            line("area", L["area"], f"=PI()*({refs['diam']}/2)^2", u["m2"])
    else:  # area typed as in Figure 23
        line("area", L["area"], round(P.area, 7), u["m2"], "area")
    line("rho", L["rho"], P.rho, u["rho"], "rho")
    line("g", L["g"], P.g, u["acc"], "g")
    line("cd", L["cd"], P.cd, u["none"], "cd")
    if weights:
        line("weight", L["weight"], f"=-{refs['launch']}*{refs['g']}", u["N"])
        line("weight_after", L["weight_after"], f"=-{refs['after']}*{refs['g']}", u["N"])
    line("dt", L["dt"], P.dt, "s", "dt")
    line("impulse", L["impulse"], P.impulse, u["Ns"], "impulse")
    line("burn", L["burn"], P.burn_time, "s", "burn_time")
    line("thrust", L["thrust"], f"={refs['impulse']}/{refs['burn']}", u["N"])
    if k_cell:
        line("k", L["k"], f"=0.5*{refs['rho']}*{refs['cd']}*{refs['area']}", "kg/m")
    return refs, r


def prefixed(refs, ws_inputs, ws_table):
    """Input refs as written on another sheet."""
    if ws_inputs is ws_table:
        return dict(refs)
    out = {}
    for k, v in refs.items():
        if v.startswith("$"):
            out[k] = f"{qsheet(ws_inputs.title)}!{v}"
        else:
            out[k] = v  # a defined name
    return out


# ------------------------------------------------------------------ the table
class Spec:
    def __init__(self, **kw):
        self.keys = kw.pop("keys")
        self.n_rows = kw.pop("n_rows")
        self.time = kw.pop("time", "prev")          # prev | ndt | typed
        self.thrust = kw.pop("thrust", "if")        # if | vlookup | rows
        self.cutoff = kw.pop("cutoff", "le")
        self.variant = kw.pop("variant", None)      # None | linear_mass | euler
        self.mistake = kw.pop("mistake", None)
        self.drag_style = kw.pop("drag_style", "paper")   # paper | half | k | paren
        self.ft = kw.pop("ft", "*3.28084")
        self.phase_table = kw.pop("phase_table", None)
        self.first_zero = kw.pop("first_zero", "typed")   # typed | formula
        self.rho_shift_base = kw.pop("rho_shift_base", None)
        self.step_typed = kw.pop("step_typed", True)
        self.lang = kw.pop("lang", "en")
        self.units = kw.pop("units", "SI")
        assert not kw, kw


def time_values(spec, dt):
    n = spec.n_rows
    if spec.time == "prev":
        out, t = [], 0.0
        for i in range(n):
            out.append(t)
            t = t + dt
        return out
    if spec.time == "ndt":
        return [i * dt for i in range(n)]
    if spec.time == "typed":
        return [round(i * dt, 10) for i in range(n)]
    raise ValueError(spec.time)


def burn_rows(spec, times, burn_time):
    on = physics.approx_le if spec.cutoff == "le" else physics.approx_lt
    nb = -1
    for i, t in enumerate(times):
        if on(t, burn_time):
            nb = i
    return nb


def fill_table(bk, layout, spec, I, times, nb):
    """Write every cell of the table. I: input refs valid on the table's sheet(s)."""
    hdr = HEADERS["imperial" if spec.units == "imperial" else spec.lang]
    for ws, c, r, key, _ in layout.headers(spec.n_rows):
        label = hdr[key]
        if spec.mistake == "feet_as_m":
            if key == "h":
                label = hdr["h_ft"]
            elif key == "h_ft":
                label = hdr["h"]
        bk.put(ws, c, r, label, font=BOLD)

    def R(key, n, here):
        ws, c, r = layout.loc(key, n)
        return xref(here, ws, c, r, absolute=False)

    cmp = "<=" if spec.cutoff == "le" else "<"
    m = spec.mistake
    euler = spec.variant == "euler"

    def mass_expr(Rr, coast):
        """The mass of a row as a team writes it when there is no mass column to point at."""
        if spec.variant == "linear_mass":
            return (f"IF({Rr('t')}{cmp}{I['burn']},{I['launch']}-{I['prop']}*{Rr('t')}/{I['burn']},"
                    f"{I['after']})")
        if m == "no_mass_drop":
            return I["launch"]
        if spec.thrust == "rows":
            return I["launch"] if not coast else I["after"]
        if "on" in spec.keys:
            return f"IF({Rr('on')},{I['launch']},{I['after']})"
        if "mass" in spec.keys and "thrust" in spec.keys:
            return f"IF({Rr('thrust')}>0,{I['launch']},{I['after']})"
        return f"IF({Rr('t')}{cmp}{I['burn']},{I['launch']},{I['after']})"

    def M(Rr, coast):
        if "mass" in spec.keys:
            return Rr("mass")
        e = mass_expr(Rr, coast)
        return e if e.startswith("$") or e.isidentifier() or "!" in e and "(" not in e else e
    for n in range(spec.n_rows):
        coast = n > nb
        for key in spec.keys:
            ws, c, r = layout.loc(key, n)
            here = ws

            def Rr(k, nn=n):
                return R(k, nn, here)
            f = None
            if key == "step":
                f = n if (spec.step_typed or n == 0) else f"={Rr('step', n - 1)}+1"
            elif key == "t":
                if spec.time == "typed":
                    f = times[n]
                elif spec.time == "ndt":
                    f = f"={Rr('step')}*{I['dt']}"
                elif n == 0:
                    f = 0 if spec.first_zero == "typed" else "=0"
                else:
                    f = f"={Rr('t', n - 1)}+{I['dt']}"
            elif key == "phase":
                f = f'=IF({Rr("t")}{cmp}{I["burn"]},"burn","coast")'
            elif key == "on":
                f = f"={Rr('t')}{cmp}{I['burn']}"
            elif key == "thrust":
                if spec.thrust == "if":
                    f = f"=IF({Rr('t')}{cmp}{I['burn']},{I['thrust']},0)"
                elif spec.thrust == "vlookup":
                    f = f"=VLOOKUP({Rr('phase')},{spec.phase_table},2,FALSE)"
                elif spec.thrust == "rows":
                    f = f"={I['thrust']}" if not coast else 0
                elif spec.thrust == "on":
                    f = f"=IF({Rr('on')},{I['thrust']},0)"
            elif key == "mass":
                if spec.thrust == "vlookup":
                    f = f"=VLOOKUP({Rr('phase')},{spec.phase_table},3,FALSE)"
                else:
                    f = "=" + mass_expr(Rr, coast)
            elif key == "weight":
                if m == "no_gravity_burn" and not coast:
                    f = 0
                else:
                    f = f"=-{M(Rr, coast)}*{I['g']}"
            elif key == "drag":
                vprev = Rr("v", n) if euler else (Rr("v", n - 1) if n > 0 else None)
                if vprev is None:
                    f = 0 if spec.first_zero == "typed" else "=0"
                else:
                    rho = I["rho"]
                    if m == "rho_typed":
                        rho = "1.2"
                    elif m == "relative_rho":
                        rho = spec.rho_shift_base(n)
                    sq = "^2"
                    if m == "drag_linear":
                        sq = ""
                    sign = "" if (m == "drag_sign" or (m == "drag_sign_burn" and not coast)) else "-"
                    if spec.drag_style == "paper":
                        f = f"={sign}0.5*{I['cd']}*{rho}*{I['area']}*{vprev}{sq}"
                    elif spec.drag_style == "half":
                        f = f"={sign}(1/2)*{rho}*{vprev}{sq}*{I['cd']}*{I['area']}"
                    elif spec.drag_style == "k":
                        f = f"={sign}{I['k']}*{vprev}{sq}"
                    elif spec.drag_style == "paren":
                        f = f"={sign}0.5*{I['cd']}*{rho}*{I['area']}*({vprev}{sq})"
            elif key == "net":
                parts = [Rr("thrust")]
                if "weight" in spec.keys:
                    parts.append("+" + Rr("weight"))
                elif not (m == "no_gravity_burn" and not coast):
                    parts.append(f"-{M(Rr, coast)}*{I['g']}")
                if "drag" in spec.keys:
                    parts.append("+" + Rr("drag"))
                f = "=" + "".join(parts)
            elif key == "a":
                f = f"={Rr('net')}/{M(Rr, coast)}"
            elif key == "v":
                if euler:
                    f = 0 if n == 0 else f"={Rr('v', n - 1)}+{Rr('a', n - 1)}*{I['dt']}"
                elif n == 0:
                    f = 0 if spec.first_zero == "typed" else "=0"
                else:
                    dt = "0.1" if (m == "dt_coast" and coast) else I["dt"]
                    f = f"={Rr('v', n - 1)}+{Rr('a')}*{dt}"
            elif key == "h":
                if euler:
                    f = 0 if n == 0 else f"={Rr('h', n - 1)}+{Rr('v', n - 1)}*{I['dt']}"
                elif n == 0:
                    f = 0 if spec.first_zero == "typed" else "=0"
                else:
                    dt = "0.1" if (m == "dt_coast" and coast) else I["dt"]
                    f = f"={Rr('h', n - 1)}+{Rr('v')}*{dt}"
            elif key == "h_ft":
                f = f"={Rr('h')}{spec.ft}"
            elif key == "tcopy":
                f = f"={Rr('t')}"
            if f is None:
                raise ValueError((key, n))
            fmt = "0.00" if key == "t" else ("0" if key == "step" else "0.000")
            bk.put(ws, c, r, f, fmt=fmt)


def solve(P, spec, times, nb, thrust=None):
    """What the table computes (the file's own scheme, mistakes included) and what the
    correct scheme gives on the same inputs."""
    T = P.impulse / P.burn_time if thrust is None else thrust
    k = P.k
    kw = dict(launch_mass=P.launch_mass, burnout_mass=P.launch_mass - P.prop_mass, thrust=T,
              burn_time=P.burn_time, dt=P.dt, g=P.g, k=k, t_end=(spec.n_rows - 1) * P.dt,
              cutoff=spec.cutoff, times=times, prop_mass=P.prop_mass)
    if spec.variant == "linear_mass":
        kw["linear_mass"] = True
    if spec.variant == "euler":
        kw["scheme"] = "euler"
    correct = physics.numerical(**kw)
    m = spec.mistake
    g = dict(kw)
    if m == "drag_sign":
        g["drag_sign"] = +1
    elif m == "drag_sign_burn":
        g["drag_sign_burn"] = +1
    elif m == "drag_linear":
        g["drag_power"] = 1
    elif m in ("no_drag", "relative_rho_blank"):
        g["k"] = 0.0
    elif m == "no_mass_drop":
        g["mass_after"] = P.launch_mass
    elif m == "no_gravity_burn":
        g["weight_in_burn"] = False
    elif m == "rho_typed":
        g["k"] = 0.5 * P.cd * 1.2 * P.area
    elif m == "dt_coast":
        g["dt_coast"] = 0.1
    elif m == "diam_as_radius":
        g["k"] = 0.5 * P.cd * P.rho * math.pi * P.diameter ** 2
    elif m == "mb_half":
        g["burnout_mass"] = P.launch_mass - P.prop_mass / 2
    gives = physics.numerical(**g) if m else correct
    return correct, gives


def write_summary(bk, ws, c, r, layout, spec, I, lang="en", style="paper", part="numerical",
                  apogee_override=None, with_time=True, with_accel=True, units="SI",
                  typed=None, label_col=None):
    """Max acceleration, max speed, apogee, time of apogee, placed at (c, r) downwards."""
    n = spec.n_rows
    rng = {k: [range_text(ws, x) for x in layout.ranges(k, n)] for k in ("t", "a", "v", "h", "h_ft")
           if k in spec.keys}
    de = lang == "de"
    imp = units == "imperial"
    labs = dict(acc="Max. Beschleunigung" if de else "Max acceleration",
                accg="in G", v="Max. Geschwindigkeit" if de else "Max Speed",
                h="Gipfelhöhe" if de else "Apogee:", t="Zeitpunkt Gipfel" if de else "Time of apogee")
    cl = cidx(c) if label_col is None else cidx(label_col)
    cv = cl + 1 if label_col is None else cidx(c)
    rows = []
    if with_accel:
        rows.append(("acc", labs["acc"], f"=MAX({','.join(rng['a'])})", "ft/s^2" if imp else "m/sec^2"))
        rows.append(("accg", labs["accg"], "={acc}/" + I["g"], "G"))
    rows.append(("v", labs["v"], f"=MAX({','.join(rng['v'])})", "ft/s" if imp else "m/sec"))
    hkey = "h_ft" if spec.mistake == "feet_as_m" else "h"
    if spec.mistake == "apogee_last":
        last = layout.loc(hkey, n - 1)
        f_ap = f"={xref(ws, last[0], last[1], last[2], absolute=False)}"
    else:
        f_ap = f"=MAX({','.join(rng[hkey])})"
    if apogee_override:
        f_ap = apogee_override.format(max=f"MAX({','.join(rng[hkey])})")
    rows.append(("h", labs["h"], f_ap, "ft" if imp else ("Meter" if de else "meters")))
    if with_time:
        # the apogee row is in the last range (the coast table when there are two)
        hr, tr = rng[hkey][-1], rng["t"][-1]
        rows.append(("t", labs["t"], f"=INDEX({tr},MATCH({{h}},{hr},0))", "s" if not de else "s"))
    cells = {}
    for key, lab, f, unit in rows:
        bk.put(ws, cl, r, lab, font=BOLD)
        text = f.format(**cells)
        if typed and key in typed:
            text = typed[key]
        bk.put(ws, cv, r, text, fmt="0.000")
        bk.put(ws, cv + 1, r, unit)
        cells[key] = ref(cv, r, absolute=False)
        if key == "h":
            bk.result(part, "apogee_m" if not imp else "apogee_ft", ws, cv, r)
        elif key == "t":
            bk.result(part, "apogee_time_s", ws, cv, r)
        elif key == "v":
            bk.result(part, "max_speed_mps" if not imp else "max_speed_fps", ws, cv, r)
        elif key == "acc":
            bk.result(part, "max_accel_fps2" if imp else "max_accel_mps2", ws, cv, r)
        r += 1
    return cells, r


class ImperialInputs(NumInputs):
    """Consistent imperial inputs: weights in lb (mass in slug = lb / g), inches, lbf-s."""

    def __init__(self, rest_lb=0.518, payload_lb=0.0243, prop_lb=0.0463, diam_in=2.01,
                 rho=0.002367, g=32.174, cd=0.95, dt=0.05, impulse=3.82, burn_time=1.65):
        self.rest_lb, self.payload_lb, self.prop_lb, self.diam_in = rest_lb, payload_lb, prop_lb, diam_in
        super().__init__(rest_mass=rest_lb / g, payload=payload_lb / g, prop_mass=prop_lb / g,
                         diameter=diam_in / 12, rho=rho, g=g, cd=cd, dt=dt, impulse=impulse,
                         burn_time=burn_time)

    @property
    def launch_mass(self):
        return (self.rest_lb + self.payload_lb) / self.g
