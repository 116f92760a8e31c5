"""Part 4: the web tool's numerical scheme (Figure 31)."""
import math

from . import physics
from .book import BLUE, BOLD, TITLE, GREY, ref, cidx, xref, qsheet

LAB = {
    "en": dict(title="Web based numerical model (Model Rocketry Simulator, Figure 31)",
               dry="Rocket Mass (dry)", casing="Mass of Engine Casing", prop="Propellant Mass",
               thrust="Thrust", impulse="Impulse", diam="Rocket Diameter", rho="Air Density",
               cd="Drag Coefficient", chute="Parachute/sheet Diameter", dt="Time Increment",
               g="Gravitational Constant", eject="Eject Time", m0="Starting mass",
               after="Mass after burnout", burn="Burn Time = Impulse/Thrust",
               dec="Mass Decrement = Propellant/Burn Time", area="Area of Rocket",
               H="Density scale height", apogee="Apogee", tap="Time of apogee", vmax="Max velocity",
               t="Time t", fd="Drag Force Fd", ft="Thrust Ft", f="Net Force F", m="Mass M",
               a="Acceleration", v="Velocity V", y="Altitude Y", rhoc="Air Density rho",
               mph="Velocity (mph)", init="start"),
    "de": dict(title="Web-Rechner numerisch (Model Rocketry Simulator, Abb. 31)",
               dry="Raketenmasse (leer)", casing="Motorhülse", prop="Treibstoffmasse",
               thrust="Schub", impulse="Impuls", diam="Durchmesser", rho="Luftdichte am Boden",
               cd="Widerstandsbeiwert", chute="Fallschirmdurchmesser", dt="Zeitschritt",
               g="Erdbeschleunigung", eject="Auswurfzeit", m0="Startmasse",
               after="Masse nach Brennschluss", burn="Brenndauer = Impuls/Schub",
               dec="Massenabnahme = Treibstoff/Brenndauer", area="Querschnittsfläche",
               H="Skalenhöhe der Dichte", apogee="Gipfelhöhe", tap="Zeitpunkt Gipfel",
               vmax="Max. Geschwindigkeit", t="Zeit t", fd="Luftwiderstand Fd", ft="Schub Ft",
               f="Resultierende Kraft F", m="Masse M", a="Beschleunigung", v="Geschwindigkeit V",
               y="Höhe Y", rhoc="Luftdichte rho", mph="Geschwindigkeit (mph)", init="Start"),
}


class WebInputs:
    def __init__(self, dry=0.245, casing=0.0241, prop=0.0211, thrust=10.21, impulse=17.0,
                 diameter=0.051, rho0=1.22, cd=0.95, chute=0.30, dt=0.05, g=9.8, eject=5.0,
                 scale_height=9500.0):
        self.dry, self.casing, self.prop, self.thrust, self.impulse = dry, casing, prop, thrust, impulse
        self.diameter, self.rho0, self.cd, self.chute, self.dt, self.g = diameter, rho0, cd, chute, dt, g
        self.eject, self.scale_height = eject, scale_height

    @property
    def m0(self):
        return self.dry + self.casing + self.prop


def build(bk, ws, top=1, left=1, lang="en", P=None, n_rows=141, order=None, row0="init",
          time="prev", variant=None, mistake=None, H_cell=True, table_top=None, table_left=None,
          mph=True, area_col=False, summary_at=None, drag_abs=True, mass_style="max",
          pasted=False, names=None, units="SI", links=None):
    P = P or WebInputs()
    L = LAB[lang]
    cL, cV, cU = cidx(left), cidx(left) + 1, cidx(left) + 2
    links = links or {}
    r = top
    bk.put(ws, cL, r, L["title"], font=TITLE)
    r += 2
    I = {}
    imp = units == "imperial"

    def line(key, lab, value, unit, role=None):
        nonlocal r
        bk.put(ws, cL, r, lab)
        if key in links:
            bk.put(ws, cV, r, links[key])
        elif role:
            bk.inp(ws, cV, r, "web." + role, value, unit)
        else:
            bk.put(ws, cV, r, value)
        bk.put(ws, cU, r, unit)
        if names and key in names:
            bk.name(names[key], ws, cV, r)
            I[key] = names[key]
        else:
            I[key] = ref(cV, r)
        r += 1

    kg = "lb" if imp else "kg"
    line("dry", L["dry"], P.dry, kg, "dry_mass")
    line("casing", L["casing"], P.casing, kg, "casing_mass")
    line("prop", L["prop"], P.prop, kg, "propellant_mass")
    line("thrust", L["thrust"], P.thrust, "lbf" if imp else "N", "thrust")
    line("impulse", L["impulse"], P.impulse, "lbf-s" if imp else "N-s", "impulse")
    line("diam", L["diam"], P.diameter, "ft" if imp else "m", "diameter")
    line("rho", L["rho"], P.rho0, "slug/ft^3" if imp else "kg/m^3", "rho0")
    line("cd", L["cd"], P.cd, "", "cd")
    line("chute", L["chute"], P.chute, "ft" if imp else "m", "parachute_diameter")
    line("dt", L["dt"], P.dt, "s", "dt")
    line("g", L["g"], P.g, "ft/s^2" if imp else "m/s^2", "g")
    line("eject", L["eject"], P.eject, "s", "eject_time")
    if H_cell:
        line("H", L["H"], P.scale_height, "ft" if imp else "m", "density_scale_height")
        Href = I["H"]
    else:
        Href = repr(P.scale_height).rstrip("0").rstrip(".") if P.scale_height != int(P.scale_height) else str(int(P.scale_height))
    r += 1
    if imp:
        # masses typed in lb; slugs = lb / g
        line("m0", "Starting mass = (dry + casing + propellant) / g",
             f"=({I['dry']}+{I['casing']}+{I['prop']})/{I['g']}", "slug")
        line("prop_s", "Propellant mass = lb / g", f"={I['prop']}/{I['g']}", "slug")
        line("after", L["after"], f"={I['m0']}-{I['prop_s']}", "slug")
        line("burn", L["burn"], f"={I['impulse']}/{I['thrust']}", "s")
        line("dec", L["dec"], f"={I['prop_s']}/{I['burn']}", "slug/s")
    else:
        if mistake == "casing_forgotten":
            line("m0", L["m0"], f"={I['dry']}+{I['prop']}", kg)
        else:
            line("m0", L["m0"], f"={I['dry']}+{I['casing']}+{I['prop']}", kg)
        line("after", L["after"], f"={I['m0']}-{I['prop']}", kg)
        line("burn", L["burn"], f"={I['impulse']}/{I['thrust']}", "s")
        line("dec", L["dec"], f"={I['prop']}/{I['burn']}", kg + "/s")
    line("area", L["area"], f"=PI()*({I['diam']}/2)^2", "ft^2" if imp else "m^2")

    # ---- the table
    order = order or ["t", "fd", "ft", "f", "m", "a", "v", "y", "rho"] + (["mph"] if mph else [])
    if area_col and "area" not in order:
        order.insert(order.index("y") + 1, "area")
    ttop = table_top or (r + 2)
    tleft = cidx(table_left) if table_left else cL
    hdr_row = ttop
    first = ttop + 1 + (1 if row0 == "init" else 0)
    heads = dict(t=L["t"], fd=L["fd"], ft=L["ft"], f=L["f"], m=L["m"], a=L["a"], v=L["v"],
                 y=L["y"], rho=L["rhoc"], mph=L["mph"], area=L["area"])
    if imp:
        heads.update(fd="Drag Fd (lbf)", ft="Thrust (lbf)", f="Net force (lbf)", m="Mass (slug)",
                     a="Acceleration (ft/s^2)", v="Velocity (ft/s)", y="Altitude (ft)", mph="Velocity (mph)")
    for i, k in enumerate(order):
        bk.put(ws, tleft + i, hdr_row, heads[k], font=BOLD)

    def C(key, n):
        return tleft + order.index(key), first + n

    def Rr(key, n):
        c, rr = C(key, n)
        return ref(c, rr, absolute=False)

    if row0 == "init":
        for k in order:
            c, rr = C(k, -1)
            if k == "t":
                bk.put(ws, c, rr, L["init"], font=GREY)
            elif k in ("v", "y"):
                bk.put(ws, c, rr, 0)
    m0_eff, prop_eff = (P.m0 / P.g, P.prop / P.g) if imp else (P.m0, P.prop)
    sol = physics.web(m0_eff, prop_eff, P.thrust, P.impulse, P.diameter, P.rho0, P.cd, P.g, P.dt,
                      (n_rows - 1) * P.dt, scale_height=P.scale_height,
                      constant_density=(variant == "constant_density"))
    gives = sol
    if mistake == "no_floor":
        gives = physics.web(P.m0, P.prop, P.thrust, P.impulse, P.diameter, P.rho0, P.cd, P.g, P.dt,
                            (n_rows - 1) * P.dt, scale_height=P.scale_height, floor_mass=False)
    elif mistake == "casing_forgotten":
        gives = physics.web(P.dry + P.prop, P.prop, P.thrust, P.impulse, P.diameter, P.rho0, P.cd,
                            P.g, P.dt, (n_rows - 1) * P.dt, scale_height=P.scale_height)
    rows = gives["rows"]
    dt = I["dt"]
    t_acc = 0.0
    for n in range(n_rows):
        first_row = n == 0 and row0 == "first"
        for k in order:
            c, rr = C(k, n)
            if pasted:
                val = {"t": rows[n]["t"], "fd": rows[n]["fd"], "ft": rows[n]["ft"], "f": rows[n]["f"],
                       "m": rows[n]["m"], "a": rows[n]["a"], "v": rows[n]["v"], "y": rows[n]["y"],
                       "rho": rows[n]["rho"], "mph": rows[n]["v"] * 2.23694,
                       "area": sol["area"]}[k]
                if k == "t":
                    val = round(n * P.dt, 10)
                bk.put(ws, c, rr, val, fmt="0.00000")
                continue
            if k == "t":
                if time == "ndt":
                    f = f"={n}*{dt}"
                elif time == "typed":
                    f = round(n * P.dt, 10)
                else:
                    f = 0 if n == 0 else f"={Rr('t', n - 1)}+{dt}"
            elif k == "rho":
                if variant == "constant_density":
                    f = f"={I['rho']}"
                elif first_row:
                    f = f"={I['rho']}"
                else:
                    f = f"={I['rho']}*EXP(-{Rr('y', n - 1)}/{Href})"
            elif k == "fd":
                if first_row:
                    f = 0
                else:
                    vp = Rr("v", n - 1)
                    tail = f"{vp}*ABS({vp})" if drag_abs else f"{vp}^2"
                    f = f"=0.5*{I['cd']}*{Rr('rho', n)}*{I['area']}*{tail}"
            elif k == "ft":
                f = f"=IF({Rr('t', n)}<{I['burn']},{I['thrust']},0)"
            elif k == "m":
                if mistake == "no_floor":
                    f = f"={I['m0']}-{I['dec']}*{Rr('t', n)}"
                elif mass_style == "max":
                    f = f"=MAX({I['m0']}-{I['dec']}*{Rr('t', n)},{I['after']})"
                else:
                    f = f"=IF({Rr('t', n)}<{I['burn']},{I['m0']}-{I['dec']}*{Rr('t', n)},{I['after']})"
            elif k == "f":
                f = f"={Rr('ft', n)}-{Rr('m', n)}*{I['g']}-{Rr('fd', n)}"
            elif k == "a":
                f = f"={Rr('f', n)}/{Rr('m', n)}"
            elif k == "v":
                f = f"={Rr('a', n)}*{dt}" if first_row else f"={Rr('v', n - 1)}+{Rr('a', n)}*{dt}"
            elif k == "y":
                if first_row:
                    f = f"={Rr('v', n)}*{dt}+0.5*{Rr('a', n)}*{dt}^2"
                else:
                    f = f"={Rr('y', n - 1)}+{Rr('v', n)}*{dt}+0.5*{Rr('a', n)}*{dt}^2"
            elif k == "mph":
                f = f"={Rr('v', n)}*3600/5280" if imp else f"={Rr('v', n)}*2.23694"
            elif k == "area":
                f = f"={I['area']}"
            bk.put(ws, c, rr, f, fmt="0.00" if k == "t" else "0.00000")
    # ---- summary
    sc, sr = summary_at or (tleft + len(order) + 1, ttop)
    sc = cidx(sc)
    cy, r1 = C("y", 0)
    _, r2 = C("y", n_rows - 1)
    ct, _ = C("t", 0)
    cv, _ = C("v", 0)
    yr = f"{ref(cy, r1)}:{ref(cy, r2)}"
    tr = f"{ref(ct, r1)}:{ref(ct, r2)}"
    vr = f"{ref(cv, r1)}:{ref(cv, r2)}"
    bk.put(ws, sc, sr, L["apogee"], font=BOLD)
    bk.put(ws, sc + 1, sr, f"=MAX({yr})", fmt="0.000")
    bk.put(ws, sc + 2, sr, "ft" if imp else "m")
    bk.result("web", "apogee_ft" if imp else "apogee_m", ws, sc + 1, sr)
    bk.put(ws, sc, sr + 1, L["tap"], font=BOLD)
    bk.put(ws, sc + 1, sr + 1, f"=INDEX({tr},MATCH({ref(sc + 1, sr, False)},{yr},0))", fmt="0.00")
    bk.put(ws, sc + 2, sr + 1, "s")
    bk.result("web", "apogee_time_s", ws, sc + 1, sr + 1)
    bk.put(ws, sc, sr + 2, L["vmax"], font=BOLD)
    bk.put(ws, sc + 1, sr + 2, f"=MAX({vr})", fmt="0.000")
    bk.put(ws, sc + 2, sr + 2, "ft/s" if imp else "m/s")
    bk.result("web", "max_speed_fps" if imp else "max_speed_mps", ws, sc + 1, sr + 2)
    from .book import col as L
    table = f"{ws.title}!{L(tleft)}{first}:{L(tleft + len(order) - 1)}{first + n_rows - 1}"
    return dict(expected=sol, gives=gives, refs=I, summary=(sc, sr), table=table)
